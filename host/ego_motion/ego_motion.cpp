#include "host/ego_motion/ego_motion.hpp"

#include <cmath>

#include "host/ego_motion/deskew.hpp"
#include "host/ego_motion/downsample.hpp"

namespace tg::ego {
namespace {

Eigen::Isometry3d exp_se3(const Vector6d& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.head<3>();
  if (w.norm() > 0) t.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  t.translation() = xi.tail<3>();
  return t;
}

Vector6d log_se3(const Eigen::Isometry3d& t) {
  Vector6d xi;
  const Eigen::AngleAxisd aa(t.linear());
  xi.head<3>() = aa.angle() * aa.axis();
  xi.tail<3>() = t.translation();
  return xi;
}

std::vector<Eigen::Vector3d> transformed(const std::vector<Eigen::Vector3d>& points, const Eigen::Isometry3d& t) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(t * p);
  return out;
}

}  // namespace

std::string_view to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInitialised: return "initialised";
    case Status::kOdometryGap: return "odometry gap: constant-velocity prior";
    case Status::kRegistrationFailed: return "registration failed: prior used, map unchanged";
    case Status::kEmptyFrame: return "empty frame: rejected";
    case Status::kOutOfOrder: return "frame out of time order: rejected";
    case Status::kJoined: return "joined the last scan (same instant, another head)";
    case Status::kMapRestarted: return "registration failed repeatedly: local map restarted at the prior";
  }
  return "unknown";
}

EgoMotionSummary summarise(const EgoMotionResult& r) {
  EgoMotionSummary s;
  s.status = r.status;
  s.time_ns = r.time_ns;
  s.world_from_vehicle = r.world_from_vehicle;
  s.points = r.points;
  s.points_not_finite = r.points_not_finite;
  s.odometry_used = r.odometry_used;
  s.keyframe = r.keyframe;
  s.correction_m = r.correction_m;
  s.speed_m_s = r.velocity(3);
  const auto& g = r.registration;
  s.keypoints = g.points;
  s.score_m = g.rms_point_to_plane_m;
  s.inlier_fraction = g.points > 0 ? static_cast<double>(g.inliers) / g.points : 0.0;
  s.iterations = g.iterations;
  s.converged = g.converged;
  s.degenerate_axes = g.degeneracy.degenerate_axes;
  s.degenerate_count = g.degeneracy.degenerate_count;
  s.min_eigen_ratio = g.degeneracy.min_ratio();
  return s;
}

EgoMotion::EgoMotion(EgoMotionConfig config)
    : config_(std::move(config)), map_(config_.level_voxels_m, config_.voxel, config_.map_keyframes) {}

void EgoMotion::reset() {
  map_.clear();
  history_.clear();
  initialised_ = false;
  velocity_.setZero();
  odometry_valid_ = false;
  failures_in_a_row_ = 0;
}

EgoMotionResult EgoMotion::update(Scan scan, const decision::Motion& odometry) {
  EgoMotionResult out;
  out.time_ns = scan.time_ns;
  out.world_from_vehicle = pose_;
  const auto same_instant_ns = static_cast<int64_t>(config_.same_instant_s * 1e9);
  const bool joins = initialised_ && std::abs(scan.time_ns - time_ns_) <= same_instant_ns;
  if (initialised_ && !joins && scan.time_ns < time_ns_) {
    out.status = Status::kOutOfOrder;
    return out;
  }
  // Non-finite points are skipped everywhere below; they keep their index so that the caller's
  // per-point attributes stay aligned with deskewed_m.
  for (const auto& p : scan.points_m) out.points += p.allFinite() ? 1 : 0;
  out.points_not_finite = static_cast<int>(scan.points_m.size()) - out.points;
  if (out.points == 0) {
    out.status = Status::kEmptyFrame;
    return out;
  }

  if (joins) {
    // The same instant from another head: the pose of the last scan, deskewed with its velocity.
    if (config_.deskew) deskew(scan.points_m, scan.dt_ns, velocity_);
    out.deskewed_m = std::move(scan.points_m);
    // The keyframe of this instant holds every head's view, or a scan of one head alone would later
    // be registered to a map of another head's part of the lining.
    if (last_was_keyframe_) {
      std::vector<Eigen::Vector3d> usable;
      for (const auto& p : out.deskewed_m) {
        if (p.allFinite()) usable.push_back(p);
      }
      map_.extend_newest(transformed(voxel_downsample(usable, config_.map_voxel_m), pose_));
      out.keyframe = true;
    }
    out.time_ns = time_ns_;
    out.prior = pose_;
    out.velocity = velocity_;
    out.odometry_used = odometry_valid_;
    out.status = Status::kJoined;
    return out;
  }

  // 1. Prior: odometry along the track, constant velocity for the rest.
  const Prior prior = predict(scan.time_ns, odometry);
  out.prior = prior.pose;
  out.odometry_used = prior.odometry_used;
  // 2. Deskew the full-resolution scan with the prior's velocity.
  if (config_.deskew) deskew(scan.points_m, scan.dt_ns, prior.velocity);
  out.deskewed_m = std::move(scan.points_m);

  if (!initialised_) {
    pose_ = prior.pose;
    time_ns_ = scan.time_ns;
    initialised_ = true;
    odometry_valid_ = odometry.valid;
    chainage_m_ = odometry.chainage_m;
    add_keyframe(out.deskewed_m, pose_);
    history_.assign(1, {time_ns_, pose_});
    velocity_ = prior.velocity;
    out.world_from_vehicle = pose_;
    out.velocity = velocity_;
    out.keyframe = true;
    out.status = Status::kInitialised;
    return out;
  }

  // 3. Register the downsampled scan to the local map, starting from the prior.
  std::vector<Eigen::Vector3d> keypoints;
  {
    std::vector<Eigen::Vector3d> usable;
    usable.reserve(out.deskewed_m.size());
    for (const auto& p : out.deskewed_m) {
      if (p.allFinite()) usable.push_back(p);
    }
    keypoints = voxel_downsample(usable, config_.registration_voxel_m);
  }
  out.registration = align(keypoints, map_.levels(), prior.pose, config_.registration);
  out.correction_m = (out.registration.T_target_source.translation() - prior.pose.translation()).norm();

  // 4. Accept or fall back to the prior; a distrusted scan never enters the map.
  const bool ok = trusted(out.registration, prior.pose, out.correction_m);
  failures_in_a_row_ = ok ? 0 : failures_in_a_row_ + 1;
  const Eigen::Isometry3d pose = ok ? out.registration.T_target_source : prior.pose;
  update_velocity(scan.time_ns, pose);
  pose_ = pose;
  time_ns_ = scan.time_ns;
  odometry_valid_ = odometry.valid;
  chainage_m_ = odometry.chainage_m;
  out.world_from_vehicle = pose_;
  out.velocity = velocity_;
  out.status = !ok ? Status::kRegistrationFailed : prior.odometry_used ? Status::kOk : Status::kOdometryGap;

  // 5. Update the local map when the train has moved on; start it again when it no longer matches
  // what the heads see (the pose continues from the prior, so the dense window stays consistent).
  last_was_keyframe_ = false;
  if (ok && needs_keyframe(pose_)) {
    add_keyframe(out.deskewed_m, pose_);
    out.keyframe = true;
  } else if (failures_in_a_row_ >= config_.restart_after_failures) {
    map_.clear();
    add_keyframe(out.deskewed_m, pose_);
    failures_in_a_row_ = 0;
    out.keyframe = true;
    out.status = Status::kMapRestarted;
  }
  return out;
}

EgoMotion::Prior EgoMotion::predict(int64_t time_ns, const decision::Motion& odometry) const {
  Prior p{pose_, Vector6d::Zero(), false};
  if (!initialised_) {
    // The world frame starts on the track at the odometry's chainage, so that world x ~ chainage.
    p.pose = Eigen::Isometry3d::Identity();
    if (odometry.valid) p.pose.translation().x() = odometry.chainage_m;
    if (odometry.valid) p.velocity(3) = odometry.direction * odometry.speed_m_s;
    p.odometry_used = odometry.valid;
    return p;
  }
  const double dt_s = static_cast<double>(time_ns - time_ns_) * 1e-9;
  Vector6d xi = velocity_ * dt_s;
  if (config_.rails_prior) {
    xi.head<3>() *= config_.rotation_rate_decay;
    xi(4) = xi(5) = 0;
  }
  if (dt_s > config_.max_scan_gap_s) xi.setZero();  // too long ago to extrapolate
  if (odometry.valid && odometry_valid_) {
    // CAN odometry observes the along-track motion: it replaces the constant-velocity guess there.
    xi(3) = odometry.chainage_m - chainage_m_;
    p.odometry_used = true;
  }
  p.pose = pose_ * exp_se3(xi);
  p.velocity = xi / dt_s;
  if (odometry.valid) p.velocity(3) = odometry.direction * odometry.speed_m_s;
  return p;
}

bool EgoMotion::trusted(const RegistrationResult& r, const Eigen::Isometry3d& prior, double correction_m) const {
  if (r.points == 0 || r.inliers < config_.min_inlier_fraction * r.points) return false;
  if (!(r.rms_point_to_plane_m <= config_.max_rms_m)) return false;
  if (!r.T_target_source.matrix().allFinite()) return false;
  const double turn_deg = Eigen::AngleAxisd(prior.linear().transpose() * r.T_target_source.linear()).angle() * 180.0 / M_PI;
  return correction_m <= config_.max_correction_m && turn_deg <= config_.max_rotation_correction_deg;
}

void EgoMotion::update_velocity(int64_t time_ns, const Eigen::Isometry3d& pose) {
  const auto baseline_ns = static_cast<int64_t>(config_.velocity_baseline_s * 1e9);
  // The newest earlier pose at least the baseline ago (the oldest kept, at the start).
  const std::pair<int64_t, Eigen::Isometry3d>* base = nullptr;
  for (const auto& h : history_) {
    if (time_ns - h.first >= baseline_ns || !base) base = &h;
  }
  if (base && time_ns - base->first >= baseline_ns / 4) {
    velocity_ = log_se3(base->second.inverse() * pose) / (static_cast<double>(time_ns - base->first) * 1e-9);
  }
  history_.emplace_back(time_ns, pose);
  // Keep just what the baseline needs.
  while (history_.size() > 2 && time_ns - history_[1].first >= baseline_ns) history_.pop_front();
}

bool EgoMotion::needs_keyframe(const Eigen::Isometry3d& pose) const {
  const Eigen::Isometry3d d = last_keyframe_pose_.inverse() * pose;
  const double angle_deg = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
  return d.translation().norm() >= config_.keyframe_spacing_m || angle_deg >= config_.keyframe_rotation_deg;
}

void EgoMotion::add_keyframe(const std::vector<Eigen::Vector3d>& deskewed, const Eigen::Isometry3d& pose) {
  std::vector<Eigen::Vector3d> usable;
  usable.reserve(deskewed.size());
  for (const auto& p : deskewed) {
    if (p.allFinite()) usable.push_back(p);
  }
  map_.add_keyframe(transformed(voxel_downsample(usable, config_.map_voxel_m), pose));
  last_keyframe_pose_ = pose;
  last_was_keyframe_ = true;
}

}  // namespace tg::ego
