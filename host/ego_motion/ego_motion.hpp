// Ego-motion of the train, one estimate for all heads (they are rigid on it): a prior from CAN
// odometry along the track and a constant-velocity model for the rest, refined by registering the
// scan to the local map, with the prior kept along the directions the scan does not observe.
// Pure: time and odometry are inputs. The vehicle x axis points towards increasing chainage (end A).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <string_view>
#include <vector>

#include "host/decision/decision.hpp"
#include "host/ego_motion/local_map.hpp"
#include "host/ego_motion/registration.hpp"

namespace tg::config {
class Node;
}

namespace tg::ego {

enum class Status : uint8_t {
  kOk = 0,                  // registered; degenerate directions (if any) took the prior
  kInitialised = 1,         // first scan: it starts the map
  kOdometryGap = 2,         // registered, but the prior had no odometry (constant velocity only)
  kRegistrationFailed = 3,  // the registration was not trusted: the prior is the pose, map unchanged
  kEmptyFrame = 4,          // no usable point: rejected, state unchanged
  kOutOfOrder = 5,          // older than the last scan: rejected, state unchanged
  kJoined = 6,              // another head's frame of the last scan's instant: takes that scan's pose
  kMapRestarted = 7,        // registration failed restart_after_failures times in a row: the map starts
                            // again from this scan at the prior pose
};
std::string_view to_string(Status s);
// The scan changed the pose estimate (it was not rejected).
inline bool accepted(Status s) { return s != Status::kEmptyFrame && s != Status::kOutOfOrder; }

struct EgoMotionConfig {
  double registration_voxel_m = 0.3;  // source downsampling for registration
  double map_voxel_m = 0.1;           // keyframe downsampling before it enters the local map
  std::vector<double> level_voxels_m = {1.0, 0.5};  // local map levels, coarse to fine
  GaussianMapConfig voxel;            // voxel_m is set per level
  RegistrationConfig registration;
  int map_keyframes = 10;
  double keyframe_spacing_m = 2.0;    // a new keyframe when the train moved this far ...
  double keyframe_rotation_deg = 2.0; // ... or turned this much since the last one
  double min_inlier_fraction = 0.3;   // below: registration failed
  double max_rms_m = 0.15;            // score above this: registration failed
  double max_correction_m = 0.5;      // registration moved the prior more than this: failed
  // ... or turned it more than this. why: a train on rails does not pitch or yaw half a degree in one
  // scan; a registration that does explains a mismatch of the map (along-track, or another head's
  // view) by tilting, and a tilt of 0.5 deg puts the lining 20 m ahead 17 cm into the envelope.
  double max_rotation_correction_deg = 0.2;
  // After this many distrusted registrations in a row the local map is the problem, not the scan (it
  // was started by one head alone, or during an odometry gap): it starts again from the current scan.
  int restart_after_failures = 5;
  double max_scan_gap_s = 1.0;        // beyond: the constant-velocity model is not trusted
  // The train runs on rails: in the vehicle frame it does not move sideways or up, and it turns only
  // as slowly as the alignment curves. So the prior takes no lateral/vertical velocity, and the
  // rotation rate is carried over damped by this factor per scan. why: along a degenerate direction
  // the estimate is the prior; an undamped constant-velocity prior would integrate its own noise there.
  bool rails_prior = true;
  double rotation_rate_decay = 0.5;
  // The velocity is the motion over at least this long. why: two heads' frames may be a few ms
  // apart, and a millimetre of registration noise over a millisecond is a metre per second.
  double velocity_baseline_s = 0.09;
  // A scan this close in time to the last one is the same instant seen by another head (heads on one
  // PTP clock and frame rate end their frames together): it joins that scan instead of being registered.
  double same_instant_s = 0.001;
  bool deskew = true;
};

EgoMotionConfig parse_ego_motion_config(config::Node& node);

struct Scan {
  int64_t time_ns = 0;                     // reference time: the pose is estimated for this instant
  std::vector<Eigen::Vector3d> points_m;   // vehicle frame, as measured
  std::vector<int32_t> dt_ns;              // each point's time minus time_ns (<= 0 usually)
};

struct EgoMotionResult {
  Status status = Status::kEmptyFrame;
  int64_t time_ns = 0;
  Eigen::Isometry3d world_from_vehicle = Eigen::Isometry3d::Identity();  // at time_ns
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();               // the prediction
  Vector6d velocity = Vector6d::Zero();    // [rad/s; m/s], vehicle axes, after this scan
  bool odometry_used = false;
  bool keyframe = false;                   // the scan entered the local map
  int points = 0;                          // finite points of the scan
  int points_not_finite = 0;
  double correction_m = 0;                 // translation between prior and result
  RegistrationResult registration;         // registration.points == 0 when not run
  std::vector<Eigen::Vector3d> deskewed_m; // the scan at full resolution, vehicle frame at time_ns
};

// What one scan's ego-motion was, in a few numbers: for the per-frame message and the logs.
struct EgoMotionSummary {
  Status status = Status::kEmptyFrame;
  int64_t time_ns = 0;
  Eigen::Isometry3d world_from_vehicle = Eigen::Isometry3d::Identity();
  double score_m = 0;            // registration RMS point-to-plane distance of the inliers (smaller: better)
  double inlier_fraction = 0;
  int points = 0;                // finite points of the scan
  int points_not_finite = 0;
  int keypoints = 0;             // registered (downsampled) points
  int iterations = 0;
  bool converged = false;
  bool odometry_used = false;
  bool keyframe = false;
  uint8_t degenerate_axes = 0;   // Degeneracy::degenerate_axes
  int degenerate_count = 0;
  double min_eigen_ratio = 0;    // smallest / largest eigenvalue of the scaled Hessian
  double correction_m = 0;       // how far registration moved the prior
  double speed_m_s = 0;          // along vehicle x
};
EgoMotionSummary summarise(const EgoMotionResult& r);

class EgoMotion {
 public:
  explicit EgoMotion(EgoMotionConfig config = {});
  EgoMotionResult update(Scan scan, const decision::Motion& odometry);
  void reset();

  bool initialised() const { return initialised_; }
  const Eigen::Isometry3d& world_from_vehicle() const { return pose_; }
  int64_t time_ns() const { return time_ns_; }
  const LocalMap& local_map() const { return map_; }
  const EgoMotionConfig& config() const { return config_; }

 private:
  struct Prior {
    Eigen::Isometry3d pose;
    Vector6d velocity;
    bool odometry_used;
  };
  Prior predict(int64_t time_ns, const decision::Motion& odometry) const;
  bool trusted(const RegistrationResult& r, const Eigen::Isometry3d& prior, double correction_m) const;
  bool needs_keyframe(const Eigen::Isometry3d& pose) const;
  void update_velocity(int64_t time_ns, const Eigen::Isometry3d& pose);
  void add_keyframe(const std::vector<Eigen::Vector3d>& deskewed, const Eigen::Isometry3d& pose);

  EgoMotionConfig config_;
  LocalMap map_;
  bool initialised_ = false;
  int64_t time_ns_ = 0;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_keyframe_pose_ = Eigen::Isometry3d::Identity();
  Vector6d velocity_ = Vector6d::Zero();
  std::deque<std::pair<int64_t, Eigen::Isometry3d>> history_;  // recent accepted poses, for velocity_
  bool odometry_valid_ = false;
  bool last_was_keyframe_ = false;  // the last registered scan entered the map: joining frames do too
  int failures_in_a_row_ = 0;       // distrusted registrations since the last trusted one
  double chainage_m_ = 0;
};

}  // namespace tg::ego
