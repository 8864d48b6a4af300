// Where the simulated train is at a given (simulated) PTP time: a constant speed, or a speed profile
// of steps (accelerate or brake to a speed, hold it, ... reverse) with piecewise-constant acceleration.
// Every simulated source of one run shares the same epoch and profile, so separate head processes
// agree on the train's position.
//
// Faster than real time: time_scale simulated seconds pass per wall-clock second. Every simulated
// source stamps its samples with sim_time_ns(wall clock) and paces itself by wall_time_ns(sample
// time), so a run at time_scale 2 delivers the same data as a real-time run, twice as fast.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace tg::sim {

struct SpeedStep {
  double to_m_s = 0.0;       // signed target speed: > 0 chainage increases (end A leads), < 0 reverse
  double accel_m_s2 = 0.3;   // magnitude of the acceleration or braking that reaches it (0: at once)
  double hold_s = 0.0;       // then this long at that speed
};

struct ConstantSpeedMotion {
  int64_t epoch_ns = 0;            // PTP time at which the train is at start_chainage_m
  double start_chainage_m = 0.0;
  double speed_m_s = 1.389;        // 5 km/h, the default inspection speed (with a profile: at the epoch)
  int direction = 1;               // +1 end A leads (chainage increases), -1 end B leads
  double time_scale = 1.0;         // simulated seconds per wall-clock second

  // A speed profile that starts at the epoch from direction * speed_m_s; after its last step the train
  // keeps the last speed. Set it after speed_m_s and direction. Empty: constant speed.
  void set_profile(std::vector<SpeedStep> steps);
  const std::vector<SpeedStep>& profile() const { return steps_; }

  double chainage_at(int64_t t_ns) const;
  double velocity_at(int64_t t_ns) const;      // signed, m/s
  double acceleration_at(int64_t t_ns) const;  // signed, m/s^2
  int direction_at(int64_t t_ns) const;        // +1, -1, or 0 at standstill (below 0.01 m/s)
  // The time from which the train stands still for good (a profile that ends at rest, or a constant
  // speed of zero); none while it will move again. A run that waits for the train to leave the tunnel
  // stops here instead of waiting for ever.
  std::optional<int64_t> rests_from_ns() const;
  // Pose of the vehicle frame in the track frame (x = chainage); on a curve, Alignment maps it on.
  Eigen::Isometry3d world_from_vehicle(int64_t t_ns) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation().x() = chainage_at(t_ns);
    return t;
  }

  // The one place time_scale is applied: simulated PTP time at a wall-clock PTP time, and back.
  int64_t sim_time_ns(int64_t wall_ns) const;
  int64_t wall_time_ns(int64_t sim_ns) const;

  // The profile as pieces of constant acceleration from t_s (after the epoch); chainage relative to
  // start_chainage_m. Empty for a constant speed.
  struct Knot {
    double t_s, s_m, v_m_s, a_m_s2;
  };
  const std::vector<Knot>& knots() const;

 private:
  const Knot* knot_at(double t_s) const;
  std::vector<SpeedStep> steps_;
  std::shared_ptr<const std::vector<Knot>> knots_;
};

// The same thing under the name it deserves now; the old name stays for the foundation's callers.
using TrainMotion = ConstantSpeedMotion;

}  // namespace tg::sim
