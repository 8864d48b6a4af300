// The ego-motion on simulated tunnel sequences with exact truth, and its behaviour on bad input: an
// empty frame, NaNs, a frame out of time order and an odometry gap each give a clear status and never
// corrupt the local map or the pose.
#include "host/ego_motion/ego_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/app/host_config.hpp"
#include "host/pipeline/pipeline.hpp"
#include "tests/support/test_env.hpp"
#include "tests/unit/ego/sim_tunnel.hpp"

namespace tg::ego {
namespace {

double along_error_m(const EgoMotionResult& r, const test::SimScan& s) {
  return r.world_from_vehicle.translation().x() - s.truth_world_from_vehicle.translation().x();
}

TEST(EgoMotion, FollowsTheTrainInASmoothTunnelWithTheOdometryAlongTrack) {
  test::SimTunnel sim({});
  EgoMotion ego;
  EgoMotionResult r;
  test::SimScan s;
  for (int k = 0; k < 30; ++k) {
    s = sim.scan(k);
    r = ego.update(std::move(s.scan), s.odometry);
    ASSERT_TRUE(r.status == Status::kOk || (k == 0 && r.status == Status::kInitialised)) << k << ": " << to_string(r.status);
  }
  // Exact odometry: the along-track position is the odometry's; the rest is registration's.
  EXPECT_NEAR(along_error_m(r, s), 0.0, 0.01);
  const Eigen::Vector3d t = r.world_from_vehicle.translation() - s.truth_world_from_vehicle.translation();
  EXPECT_LT(std::hypot(t.y(), t.z()), 0.03);
  EXPECT_LT(Eigen::AngleAxisd(r.world_from_vehicle.linear()).angle(), 0.2 * M_PI / 180);
  EXPECT_NEAR(r.velocity(3), 10.0 / 3.6, 0.05);
}

TEST(EgoMotion, KeepsTheOdometryScaleErrorAlongADegenerateTubeAndNoMore) {
  test::SimTunnelConfig c;
  c.odometry_scale = 1.01;
  test::SimTunnel sim(c);
  EgoMotion ego;
  EgoMotionResult r;
  test::SimScan s;
  for (int k = 0; k < 40; ++k) {
    s = sim.scan(k);
    r = ego.update(std::move(s.scan), s.odometry);
  }
  // Registration alone slides by metres here (PCL NDT: -9 % in the benchmark); the prior is kept.
  const double travelled = s.truth_world_from_vehicle.translation().x() - c.start_chainage_m;
  EXPECT_NEAR(along_error_m(r, s) / travelled, 0.01, 0.002);
}

TEST(EgoMotion, BadInputGivesAClearStatusAndLeavesTheStateAlone) {
  test::SimTunnel sim({});
  EgoMotion ego;
  for (int k = 0; k < 5; ++k) {
    auto s = sim.scan(k);
    ego.update(std::move(s.scan), s.odometry);
  }
  const Eigen::Isometry3d pose = ego.world_from_vehicle();
  const int64_t time = ego.time_ns();
  const size_t voxels = ego.local_map().voxels(), keyframes = ego.local_map().keyframes();
  auto unchanged = [&] {
    EXPECT_TRUE(ego.world_from_vehicle().isApprox(pose));
    EXPECT_EQ(ego.time_ns(), time);
    EXPECT_EQ(ego.local_map().voxels(), voxels);
    EXPECT_EQ(ego.local_map().keyframes(), keyframes);
  };
  auto next = sim.scan(5);

  Scan empty;
  empty.time_ns = next.scan.time_ns;
  EXPECT_EQ(ego.update(empty, next.odometry).status, Status::kEmptyFrame);
  unchanged();

  Scan nan = next.scan;
  for (auto& p : nan.points_m) p = Eigen::Vector3d::Constant(std::nan(""));
  const auto rn = ego.update(nan, next.odometry);
  EXPECT_EQ(rn.status, Status::kEmptyFrame);
  EXPECT_EQ(rn.points_not_finite, static_cast<int>(nan.points_m.size()));
  unchanged();

  Scan old = sim.scan(3).scan;
  EXPECT_EQ(ego.update(old, next.odometry).status, Status::kOutOfOrder);
  unchanged();
  // The last scan's instant again (another head): joins it, with its pose; nothing else changes.
  Scan same = sim.scan(4).scan;
  const auto rs = ego.update(same, next.odometry);
  EXPECT_EQ(rs.status, Status::kJoined);
  EXPECT_TRUE(rs.world_from_vehicle.isApprox(pose));
  EXPECT_EQ(rs.deskewed_m.size(), same.points_m.size());
  unchanged();

  // Some NaNs among good points: registered, the NaNs counted, none in the map or the output pose.
  Scan partly = next.scan;
  for (size_t i = 0; i < partly.points_m.size(); i += 10) partly.points_m[i].x() = std::nan("");
  const auto rp = ego.update(partly, next.odometry);
  EXPECT_EQ(rp.status, Status::kOk);
  EXPECT_GT(rp.points_not_finite, 100);
  EXPECT_TRUE(rp.world_from_vehicle.matrix().allFinite());
  EXPECT_NEAR(along_error_m(rp, next), 0.0, 0.01);
}

TEST(EgoMotion, OdometryGapFallsBackToConstantVelocityAndSaysSo) {
  test::SimTunnel sim({});
  EgoMotion ego;
  for (int k = 0; k < 10; ++k) {
    auto s = sim.scan(k);
    ego.update(std::move(s.scan), s.odometry);
  }
  test::SimScan s;
  EgoMotionResult r;
  for (int k = 10; k < 15; ++k) {
    s = sim.scan(k);
    decision::Motion none;  // invalid: CAN silent
    r = ego.update(std::move(s.scan), none);
    EXPECT_EQ(r.status, Status::kOdometryGap) << k;
    EXPECT_FALSE(r.odometry_used);
  }
  // Constant speed in the simulator: the constant-velocity model carries the along-track motion.
  EXPECT_NEAR(along_error_m(r, s), 0.0, 0.02);
  // Odometry back: the first scan has no odometry increment yet, the next one does.
  s = sim.scan(15);
  EXPECT_EQ(ego.update(std::move(s.scan), s.odometry).status, Status::kOdometryGap);
  s = sim.scan(16);
  r = ego.update(std::move(s.scan), s.odometry);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_NEAR(along_error_m(r, s), 0.0, 0.02);
}

TEST(EgoMotion, UntrustedRegistrationUsesThePriorAndLeavesTheMapAloneUntilItFailsRepeatedly) {
  test::SimTunnel sim({});
  EgoMotionConfig c;
  c.max_rms_m = 1e-6;  // nothing passes: every registration is distrusted
  c.restart_after_failures = 4;
  EgoMotion ego(c);
  auto s0 = sim.scan(0);
  EXPECT_EQ(ego.update(std::move(s0.scan), s0.odometry).status, Status::kInitialised);
  const size_t keyframes = ego.local_map().keyframes();
  for (int k = 1; k < 9; ++k) {
    auto s = sim.scan(k);
    const auto r = ego.update(std::move(s.scan), s.odometry);
    EXPECT_TRUE(r.world_from_vehicle.isApprox(r.prior));
    // Every 4th failure in a row: the map no longer fits what the heads see and starts again here.
    if (k % 4 == 0) {
      EXPECT_EQ(r.status, Status::kMapRestarted) << k;
      EXPECT_TRUE(r.keyframe);
      EXPECT_EQ(ego.local_map().keyframes(), 1u);
    } else {
      EXPECT_EQ(r.status, Status::kRegistrationFailed) << k;
      EXPECT_FALSE(r.keyframe);
      EXPECT_EQ(ego.local_map().keyframes(), keyframes);
    }
  }
}

TEST(EgoMotion, ARegistrationThatTurnsThePriorMoreThanARailVehicleCanIsDistrusted) {
  test::SimTunnel sim({});
  EgoMotionConfig c;
  c.max_rotation_correction_deg = 1e-4;  // any real registration turns the prior a little more
  EgoMotion ego(c);
  auto s0 = sim.scan(0);
  ego.update(std::move(s0.scan), s0.odometry);
  auto s1 = sim.scan(1);
  const auto r = ego.update(std::move(s1.scan), s1.odometry);
  EXPECT_EQ(r.status, Status::kRegistrationFailed);
  EXPECT_TRUE(r.world_from_vehicle.isApprox(r.prior));
}

TEST(EgoMotion, LocalMapMemoryIsBoundedByItsKeyframes) {
  test::SimTunnelConfig c;
  c.speed_m_s = 20.0;  // 2 m per scan: a keyframe every scan
  test::SimTunnel sim(c);
  EgoMotionConfig ec;
  ec.map_keyframes = 4;
  EgoMotion ego(ec);
  size_t most = 0;
  for (int k = 0; k < 30; ++k) {
    auto s = sim.scan(k);
    ego.update(std::move(s.scan), s.odometry);
    EXPECT_LE(ego.local_map().keyframes(), 4u);
    if (k == 10) most = ego.local_map().voxels();
  }
  EXPECT_LT(ego.local_map().voxels(), most * 2);  // slides, does not grow
}

}  // namespace
}  // namespace tg::ego

namespace tg::pipeline {
namespace {

// The pipeline works on the dense map: N frames of every head, deskewed into the current frame.
TEST(PipelineDenseMap, AccumulatesNFramesAndPublishesTheEgoMotion) {
  test::SimTunnel sim({});
  // The demo's configuration (envelope, ROI boxes of the car body and the arm), head F1 only.
  PipelineConfig pc = host::load_host_config(test::source("deploy/config/demo/host.yaml")).pipeline;
  pc.head_end = {{"F1", 1}};
  Pipeline pipe(pc);
  CycleOutput out;
  for (int k = 0; k < 14; ++k) {
    auto s = sim.scan(k);
    ingest::AssembledFrame f;
    f.head_id = "F1";
    f.frame_id = k;
    f.vehicle_from_lidar = test::demo_head_f1();
    f.start_ns = s.scan.time_ns - 100'000'000;
    f.duration_ns = 100'000'000;
    const Eigen::Isometry3d lidar_from_vehicle = f.vehicle_from_lidar.inverse();
    for (size_t i = 0; i < s.scan.points_m.size(); ++i) {
      f.points.push_back({(lidar_from_vehicle * s.scan.points_m[i]).cast<float>(),
                          static_cast<int32_t>(s.scan.dt_ns[i] + 100'000'000), 40, 0});
    }
    // Returns the ROI filter must drop before registration: the car body, the arm, beyond range, NaN.
    // Reflectivity 7 marks them; none may reach the dense map.
    const Eigen::Vector3d bad_vehicle[] = {{0.0, 0.0, 2.0}, {0.0, 1.0, 5.0}, {80.0, 0.0, 5.0}};
    for (const auto& b : bad_vehicle) {
      for (int i = 0; i < 50; ++i) f.points.push_back({(lidar_from_vehicle * b).cast<float>(), 0, 7, 0});
    }
    f.points.push_back({Eigen::Vector3f::Constant(std::nanf("")), 0, 7, 0});
    CycleInput in;
    in.frames = {&f, &f};  // the same frame twice (a paired head seen again): counted once
    in.time_ns = s.scan.time_ns;
    in.motion = s.odometry;
    out = pipe.process(in);
    EXPECT_TRUE(out.ego.status == ego::Status::kOk || k == 0) << ego::to_string(out.ego.status);
    EXPECT_EQ(out.map_frames, std::min(k + 1, 10));
  }
  // Every point of the 10 frames that passed the ROI filter (the car body and arm boxes drop a few);
  // besides them, the demo keeps approach-long evidence of the 4 frames that left the window (what
  // they saw near the envelope ahead: densify.approach_evidence).
  const auto& map = pipe.dense_map();
  const auto window_points = static_cast<size_t>(
      std::count_if(map.begin(), map.end(), [](const densify::DensePoint& p) { return p.frame_slot != densify::kEvidenceSlot; }));
  EXPECT_GT(window_points, 10u * 20'000u);
  EXPECT_LE(window_points, 10u * 24'000u);
  EXPECT_LE(map.size() - window_points, 4u * 24'000u);
  EXPECT_GT(out.ego.inlier_fraction, 0.5);
  EXPECT_LT(out.ego.score_m, 0.05);
  EXPECT_TRUE(out.ego.degenerate_axes & 8u);  // along-track, in this smooth tube
  for (const auto& p : pipe.dense_map()) ASSERT_NE(p.reflectivity, 7) << p.xyz_m.transpose();
  EXPECT_EQ(out.roi.excluded, 100);  // car body and arm boxes
  EXPECT_GE(out.roi.out_of_range, 50);
  EXPECT_EQ(out.roi.not_finite, 1);
}

ingest::AssembledFrame assembled(const lidar::LidarFrame& lf, const std::string& head, int64_t id, const Eigen::Isometry3d& mount) {
  ingest::AssembledFrame f;
  f.head_id = head;
  f.frame_id = id;
  f.start_ns = lf.start_ns;
  f.duration_ns = lf.duration_ns;
  f.vehicle_from_lidar = mount;
  for (const auto& p : lf.points) f.points.push_back({{p.x_m, p.y_m, p.z_m}, p.time_offset_ns, p.reflectivity, p.tag});
  return f;
}

// The demo's heads F1 and F2 (both end A) over a tunnel with one bracket: the integration tests' system.
test::SimTunnelConfig two_heads_and_a_bracket() {
  test::SimTunnelConfig c;
  c.start_chainage_m = 0;
  c.heads = {test::demo_head_f1(), test::demo_head_f2()};
  c.obstacles.push_back(test::bracket_on_lining(0, 10.75, 67.0, {0.10, 0.15, 0.14}));
  return c;
}

PipelineConfig demo_pipeline_of_f1_f2() {
  PipelineConfig pc = host::load_host_config(test::source("deploy/config/demo/host.yaml")).pipeline;
  pc.head_end = {{"F1", 1}, {"F2", 1}};
  return pc;
}

// The simulator's train motion of such a tunnel (SimTunnel's epoch), for the true pose.
sim::ConstantSpeedMotion truth_motion_of(const test::SimTunnelConfig& c) {
  sim::ConstantSpeedMotion m;
  m.epoch_ns = 1'000'000'000'000;
  m.start_chainage_m = c.start_chainage_m;
  m.speed_m_s = c.speed_m_s;
  return m;
}

// Two heads on one clock, cycles as tg-host runs them: each frame triggers one, paired with the
// other head's latest, in either arrival order. The second frame of an instant joins the first (its
// pose, its keyframe): a scan of one head must never be registered to a map of the other head's
// part of the lining alone (that put the vehicle 16 cm off in the live system).
TEST(PipelineDenseMap, TwoHeadsOfOneInstantShareOnePoseAndOneKeyframe) {
  const test::SimTunnelConfig c = two_heads_and_a_bracket();
  test::SimTunnel sim(c);
  Pipeline pipe(demo_pipeline_of_f1_f2());
  ingest::AssembledFrame latest[2];
  CycleOutput out;
  for (int n = 0; n < 20; ++n) {
    const size_t first = n % 3 == 0 ? 1 : 0;  // F2 sometimes arrives first
    for (size_t h : {first, 1 - first}) {
      latest[h] = assembled(sim.head_frame(h, n), h ? "F2" : "F1", n, c.heads[h]);
      CycleInput in;
      in.time_ns = latest[h].start_ns + latest[h].duration_ns;
      for (const auto& f : latest) {
        if (!f.points.empty()) in.frames.push_back(&f);
      }
      in.motion = sim.odometry_at(in.time_ns);
      out = pipe.process(in);
      if (n > 0) {
        EXPECT_EQ(out.ego.status, h == first ? ego::Status::kOk : ego::Status::kJoined) << n << " " << h;
      }
    }
  }
  const Eigen::Isometry3d truth = sim::map_from_vehicle(sim.world(), truth_motion_of(c), out.ego.time_ns);
  const Eigen::Vector3d e = out.ego.world_from_vehicle.translation() - truth.translation();
  EXPECT_LT(std::hypot(e.y(), e.z()), 0.01) << e.transpose();
  EXPECT_NEAR(e.x(), 0.0, 0.01);
  EXPECT_EQ(out.map_frames, 10);  // instants, each with both heads
  EXPECT_GT(pipe.dense_map().size(), 10u * 2u * 20'000u);
}

// What a loaded CI machine did to the live system: head F1 (which also sends the odometry) started
// late, so the map began with head F2's view alone and no odometry while the train already moved;
// F1's first frames then came too late, and from then on every scan of both heads was registered to
// a map of F2's patch of lining that the train was leaving. A registration that pitched 0.5 deg to
// explain the along-track mismatch was taken, the prior carried it, and the lining 15-20 m ahead
// appeared 13 cm inside the antennas' envelope. The pose must stay on the track and the map recover.
TEST(PipelineDenseMap, AMapStartedByOneHeadWithoutOdometryRecoversAndNeverTiltsThePose) {
  const test::SimTunnelConfig c = two_heads_and_a_bracket();
  test::SimTunnel sim(c);
  Pipeline pipe(demo_pipeline_of_f1_f2());
  const sim::ConstantSpeedMotion truth_motion = truth_motion_of(c);
  ingest::AssembledFrame latest[2];
  auto cycle = [&](size_t h, int64_t n, bool odometry) {
    latest[h] = assembled(sim.head_frame(h, n), h ? "F2" : "F1", n, c.heads[h]);
    CycleInput in;
    in.time_ns = latest[h].start_ns + latest[h].duration_ns;
    for (const auto& f : latest) {
      if (!f.points.empty() && f.start_ns + f.duration_ns <= in.time_ns) in.frames.push_back(&f);
    }
    if (odometry) in.motion = sim.odometry_at(in.time_ns);
    return pipe.process(in);
  };
  // F2 alone, no odometry, for three instants; F1's first two frames late; then both, with odometry.
  for (int64_t n = 0; n < 3; ++n) cycle(1, n, false);
  EXPECT_EQ(cycle(0, 0, true).ego.status, ego::Status::kOutOfOrder);
  EXPECT_EQ(cycle(0, 1, true).ego.status, ego::Status::kOutOfOrder);
  EXPECT_EQ(cycle(0, 2, true).ego.status, ego::Status::kJoined);
  int ok_in_last_10 = 0;
  double worst_tilt_deg = 0;
  for (int64_t n = 3; n < 40; ++n) {
    for (size_t h : {size_t{0}, size_t{1}}) {
      const CycleOutput out = cycle(h, n, true);
      if (h == 1) continue;
      const Eigen::Isometry3d truth = sim::map_from_vehicle(sim.world(), truth_motion, out.ego.time_ns);
      const Eigen::Matrix3d r = truth.linear().transpose() * out.ego.world_from_vehicle.linear();
      worst_tilt_deg = std::max(worst_tilt_deg, Eigen::AngleAxisd(r).angle() * 180 / M_PI);
      if (n >= 30 && out.ego.status == ego::Status::kOk) ++ok_in_last_10;
    }
  }
  // 0.1 deg tilts the lining 20 m ahead by 3.5 cm, the envelope's margin.
  EXPECT_LT(worst_tilt_deg, 0.1);
  EXPECT_GE(ok_in_last_10, 9) << "the map did not recover: registration keeps failing";
}

}  // namespace
}  // namespace tg::pipeline
