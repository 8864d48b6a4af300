// tg-bench-registration: runs this project's registration and pcl::NormalDistributionsTransform on
// the real HDL-32E pair, the real KITTI 5-frame sequence and simulated tunnel sequences with exact
// truth, writes their estimates and times (results_cpp.json) and the very same inputs for the Python
// peers (manifest.json + float32 .bin files), which peers.py runs and report.py tabulates.
// One thread throughout. run.sh is the one command.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "firmware/lidar/ouster/frame_assembler.hpp"
#include "firmware/lidar/ouster/metadata.hpp"
#include "firmware/lidar/pcap/pcap_reader.hpp"
#include "common/config.hpp"
#include "host/densify/dense_window.hpp"
#include "host/ego_motion/downsample.hpp"
#include "host/ego_motion/ego_motion.hpp"
#include "host/tools/cloud_io/cloud_io.hpp"
#include "tests/bench/registration/pcl_ndt.hpp"
#include "tests/unit/ego/sim_tunnel.hpp"

namespace {

using namespace tg;
using json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

json to_json(const Eigen::Isometry3d& t) {
  json j = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(t.matrix()(r, c));
  return j;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void write_bin(const std::string& path, const std::vector<Eigen::Vector3d>& pts) {
  std::vector<float> buf;
  buf.reserve(pts.size() * 3);
  for (const auto& p : pts) {
    if (!p.allFinite()) continue;
    buf.push_back(static_cast<float>(p.x()));
    buf.push_back(static_cast<float>(p.y()));
    buf.push_back(static_cast<float>(p.z()));
  }
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size() * 4));
}

// Settings shared by every method where they mean the same thing.
constexpr double kSourceVoxel = 0.3;  // registration downsampling of the source
constexpr double kTargetVoxel = 0.1;  // target / map downsampling

struct PairOut {
  Eigen::Isometry3d T;
  double ms;
};

// This project's scan-to-map registration used scan-to-scan: the target becomes the map.
PairOut ours_pair(const std::vector<Eigen::Vector3d>& target, const std::vector<Eigen::Vector3d>& source,
                  const Eigen::Isometry3d& guess, const std::vector<double>& levels, int repeats, double* map_ms) {
  ego::RegistrationConfig rc;
  std::vector<double> times;
  Eigen::Isometry3d T = guess;
  for (int rep = 0; rep < repeats; ++rep) {
    auto t0 = Clock::now();
    const auto target_ds = ego::voxel_downsample(target, kTargetVoxel);
    std::vector<ego::GaussianVoxelMap> maps;
    for (double v : levels) {
      ego::GaussianMapConfig gc;
      gc.voxel_m = v;
      maps.emplace_back(gc);
      maps.back().update(target_ds, +1);
    }
    if (map_ms) *map_ms = ms_since(t0);
    std::vector<const ego::GaussianVoxelMap*> ptrs;
    for (const auto& m : maps) ptrs.push_back(&m);
    t0 = Clock::now();
    const auto keypoints = ego::voxel_downsample(source, kSourceVoxel);
    const auto r = ego::align(keypoints, ptrs, guess, rc);
    times.push_back(ms_since(t0));
    T = r.T_target_source;
  }
  return {T, median(times)};
}

PairOut ndt_pair(const std::vector<Eigen::Vector3d>& target, const std::vector<Eigen::Vector3d>& source,
                 const Eigen::Isometry3d& guess, int repeats) {
  const auto target_ds = ego::voxel_downsample(target, kTargetVoxel);
  const auto keypoints = ego::voxel_downsample(source, kSourceVoxel);
  std::vector<double> times;
  Eigen::Isometry3d T = guess;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto r = bench::pcl_ndt(target_ds, keypoints, guess, {});
    times.push_back(r.target_ms + r.align_ms);
    T = r.T_target_source;
  }
  return {T, median(times)};
}

// A real pair or sequence of clouds registered pairwise (target i, source j) by both C++ methods.
json run_pairs(const std::string& name, const std::vector<std::vector<Eigen::Vector3d>>& clouds,
               const std::vector<std::pair<int, int>>& pairs, const std::vector<double>& levels, int repeats,
               const fs::path& out, json& manifest) {
  json d = {{"name", name}, {"kind", "pairs"}};
  json frames = json::array();
  for (size_t i = 0; i < clouds.size(); ++i) {
    const std::string f = name + "_" + std::to_string(i) + ".bin";
    write_bin((out / f).string(), clouds[i]);
    frames.push_back(f);
  }
  json mp = json::array();
  json ours = json::array(), ndt = json::array();
  for (auto [t, s] : pairs) {
    const Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
    mp.push_back({{"target", t}, {"source", s}, {"init", to_json(guess)}});
    double map_ms = 0;
    const auto o = ours_pair(clouds[static_cast<size_t>(t)], clouds[static_cast<size_t>(s)], guess, levels, repeats, &map_ms);
    ours.push_back({{"T", to_json(o.T)}, {"ms", o.ms}, {"map_ms", map_ms}});
    const auto n = ndt_pair(clouds[static_cast<size_t>(t)], clouds[static_cast<size_t>(s)], guess, repeats);
    ndt.push_back({{"T", to_json(n.T)}, {"ms", n.ms}});
    std::fprintf(stderr, "  %s %d->%d: ours %.1f ms, pcl ndt %.1f ms\n", name.c_str(), t, s, o.ms, n.ms);
  }
  d["frames"] = frames;
  d["pairs"] = mp;
  manifest["datasets"].push_back(d);
  return {{"name", name}, {"methods", {{"ours", ours}, {"pcl_ndt", ndt}}}, {"points", clouds[0].size()}};
}

struct SimCase {
  std::string name;
  test::SimTunnelConfig config;
};

// Wall thickness: spread (std) of the arch residual of points 6-14 m ahead on the lining; the
// newest frame alone vs the dense map.
double arch_spread_m(const test::SimTunnel& sim, const Eigen::Isometry3d& truth, const std::vector<Eigen::Vector3f>& pts) {
  double s = 0, s2 = 0;
  int n = 0;
  for (const auto& pf : pts) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (p.x() < 6 || p.x() > 14 || p.z() < 4.5) continue;
    const double r = sim.arch_residual_m(truth * p);
    if (std::abs(r) > 0.1) continue;  // obstacles, not the lining
    s += r;
    s2 += r * r;
    ++n;
  }
  if (n < 10) return 0;
  const double m = s / n;
  return std::sqrt(std::max(0.0, s2 / n - m * m));
}

json run_sim(const SimCase& c, int frames, const ego::EgoMotionConfig& ego_config, const fs::path& out, json& manifest) {
  test::SimTunnel sim(c.config);
  ego::EgoMotion ego(ego_config);
  densify::DenseWindow window;
  json poses_truth = json::array(), poses_ours = json::array(), ms_ours = json::array(), status = json::array();
  json ndt = json::array(), frames_json = json::array(), pairs = json::array(), odom = json::array();
  json dense = json::array();
  std::vector<Eigen::Vector3d> previous;  // previous scan deskewed, for the scan-to-scan peers
  Eigen::Isometry3d ndt_pose = Eigen::Isometry3d::Identity();
  double prev_odom = 0, prev_truth_x = 0;
  int degenerate_along = 0, points_per_frame = 0;
  std::vector<double> thickness_single, thickness_dense;
  for (int k = 0; k < frames; ++k) {
    test::SimScan s = sim.scan(k);
    points_per_frame = static_cast<int>(s.scan.points_m.size());
    // The peers get the scan deskewed with the odometry's velocity: the same information ours has.
    std::vector<Eigen::Vector3d> deskewed_odom = s.scan.points_m;
    for (size_t i = 0; i < deskewed_odom.size(); ++i) deskewed_odom[i].x() += s.odometry.speed_m_s * s.scan.dt_ns[i] * 1e-9;
    auto t0 = Clock::now();
    auto r = ego.update(std::move(s.scan), s.odometry);
    const double ms = ms_since(t0);
    if (k > 0) ms_ours.push_back(ms);
    if (r.registration.degeneracy.degenerate_axes & (1u << 3)) ++degenerate_along;
    status.push_back(static_cast<int>(r.status));
    poses_truth.push_back(to_json(s.truth_world_from_vehicle));
    poses_ours.push_back(to_json(r.world_from_vehicle));
    odom.push_back(s.odometry.chainage_m);
    // Densify and measure the wall.
    densify::FramePoints fp;
    fp.time_ns = r.time_ns;
    fp.world_from_vehicle = r.world_from_vehicle;
    fp.xyz_m = r.deskewed_m;
    window.insert(fp);
    if (k >= 10 && k % 10 == 0 && c.config.curve_radius_m == 0) {
      std::vector<densify::DensePoint> map;
      window.dense_map(r.world_from_vehicle, r.time_ns, map);
      std::vector<Eigen::Vector3f> all, newest;
      for (const auto& p : map) {
        all.push_back(p.xyz_m);
        if (p.frame_slot == 0) newest.push_back(p.xyz_m);
      }
      thickness_single.push_back(arch_spread_m(sim, s.truth_world_from_vehicle, newest));
      thickness_dense.push_back(arch_spread_m(sim, s.truth_world_from_vehicle, all));
      dense.push_back({{"frame", k}, {"points_before", newest.size()}, {"points_after", all.size()},
                       {"frames", window.frames()}});
    }
    // PCL NDT scan-to-scan from the odometry guess, chained.
    const std::string f = c.name + "_" + std::to_string(k) + ".bin";
    write_bin((out / f).string(), deskewed_odom);
    frames_json.push_back(f);
    if (k > 0) {
      Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
      guess.translation().x() = s.odometry.chainage_m - prev_odom;
      pairs.push_back({{"target", k - 1}, {"source", k}, {"init", to_json(guess)}});
      const auto target_ds = ego::voxel_downsample(previous, kTargetVoxel);
      t0 = Clock::now();
      const auto keypoints = ego::voxel_downsample(deskewed_odom, kSourceVoxel);
      const auto n = bench::pcl_ndt(target_ds, keypoints, guess, {});
      const double nms = ms_since(t0);
      ndt.push_back({{"T", to_json(n.T_target_source)}, {"ms", nms}});
      ndt_pose = ndt_pose * n.T_target_source;
    }
    prev_odom = s.odometry.chainage_m;
    prev_truth_x = s.truth_world_from_vehicle.translation().x();
    previous = std::move(deskewed_odom);
    if (k % 25 == 0) std::fprintf(stderr, "  %s frame %d/%d: ours %.2f ms (%s)\n", c.name.c_str(), k, frames, ms,
                                  std::string(ego::to_string(r.status)).c_str());
  }
  (void)prev_truth_x;
  json ours = json::array();
  for (size_t k = 1; k < poses_ours.size(); ++k) {
    // Consecutive relative motions, the common format of every method.
    auto get = [&](const json& j) {
      Eigen::Isometry3d t;
      for (int i = 0; i < 16; ++i) t.matrix()(i / 4, i % 4) = j[static_cast<size_t>(i)].get<double>();
      return t;
    };
    ours.push_back({{"T", to_json(get(poses_ours[k - 1]).inverse() * get(poses_ours[k]))}, {"ms", ms_ours[k - 1]}});
  }
  json d = {{"name", c.name}, {"kind", "sequence"}, {"frames", frames_json}, {"pairs", pairs}, {"truth_poses", poses_truth},
            {"odometry_chainage_m", odom}, {"odometry_scale", c.config.odometry_scale}};
  manifest["datasets"].push_back(d);
  return {{"name", c.name},
          {"methods", {{"ours", ours}, {"pcl_ndt", ndt}}},
          {"points", points_per_frame},
          {"ours_status", status},
          {"ours_degenerate_along_track_frames", degenerate_along},
          {"dense", dense},
          {"wall_sigma_single_m", median(thickness_single)},
          {"wall_sigma_dense_m", median(thickness_dense)}};
}

// The 3-frame Ouster OS-1-128 capture, decoded by the project's own decoder (firmware/lidar/ouster).
std::vector<std::vector<Eigen::Vector3d>> ouster_frames(const fs::path& pcap, const fs::path& metadata_path) {
  lidar::ouster::FrameAssembler assembler(lidar::ouster::load_metadata(metadata_path.string()));
  std::vector<lidar::ouster::SensorFrame> frames;
  auto reader = pcap::PcapReader::open(pcap.string());
  while (auto d = reader.next()) {
    if (d->dst_port == 7502) assembler.add(d->payload, frames);
  }
  assembler.flush(frames);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto& f : frames) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : f.frame.points) {
      const Eigen::Vector3d v(p.x_m, p.y_m, p.z_m);
      if (v.allFinite() && v.norm() > 1.0 && v.norm() < 100.0) pts.push_back(v);
    }
    out.push_back(std::move(pts));
  }
  return out;
}

std::vector<double> pair_levels() {
  // A last, finer level for pairs registered from identity with full clouds on both sides.
  return {2.0, 1.0, 0.5, 0.25};
}

std::vector<Eigen::Vector3d> range_filtered(const cloud_io::Cloud& c, double min_m, double max_m) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : c.xyz_m) {
    const double r = p.norm();
    if (r >= min_m && r <= max_m && p.allFinite()) out.push_back(p);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tg-bench-registration: this project's registration vs PCL NDT (small_gicp and KISS-ICP: peers.py)"};
  std::string out_dir = "bench-registration";
  std::string data = TG_SHARED_DATA;
  bool smoke = false;
  int sim_frames = 150, repeats = 5;
  app.add_option("--out", out_dir, "output folder (inputs for peers.py, results_cpp.json)");
  app.add_option("--data", data, "shared real data folder");
  app.add_option("--sim-frames", sim_frames, "frames per simulated sequence");
  app.add_option("--repeats", repeats, "runs per real pair (median time)");
  app.add_flag("--smoke", smoke, "a few simulated frames only, no real data (ctest)");
  bool sim_only = false;
  app.add_flag("--sim-only", sim_only, "simulated sequences only");
  std::string ego_config_path;
  app.add_option("--ego-config", ego_config_path, "YAML with host.yaml's ego_motion keys (default: built-in defaults)");
  CLI11_PARSE(app, argc, argv);
  ego::EgoMotionConfig ego_config;
  if (!ego_config_path.empty()) {
    auto node = config::Node::load_file(ego_config_path);
    ego_config = ego::parse_ego_motion_config(node);
  }
  if (const char* env = std::getenv("TG_SHARED_DATA")) data = env;
  const fs::path out(out_dir);
  fs::create_directories(out);
  json manifest = {{"datasets", json::array()}}, results = {{"datasets", json::array()}};
  if (smoke) {
    sim_frames = 12;
    repeats = 1;
  }

  const fs::path real = fs::path(data) / "real";
  if (!smoke && !sim_only) {
    const fs::path hdl = real / "hdl32_pair_koide3";
    if (fs::exists(hdl / "251370668.pcd")) {
      std::fprintf(stderr, "HDL-32E pair\n");
      const auto target = cloud_io::read_pcd((hdl / "251370668.pcd").string());
      const auto source = cloud_io::read_pcd((hdl / "251371071.pcd").string());
      auto r = run_pairs("hdl32_pair", {range_filtered(target, 1.0, 100), range_filtered(source, 1.0, 100)}, {{0, 1}},
                         pair_levels(), repeats, out, manifest);
      r["truth"] = {{"fast_gicp", to_json(cloud_io::read_matrix4((hdl / "relative.txt").string()))},
                    {"small_gicp", to_json(cloud_io::read_matrix4((hdl / "relative_small_gicp.txt").string()))}};
      results["datasets"].push_back(r);
    } else {
      results["missing"].push_back((hdl / "251370668.pcd").string());
    }
    const fs::path ouster = real / "ouster_sdk_pcaps";
    const fs::path os_pcap = ouster / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
    if (fs::exists(os_pcap)) {
      std::fprintf(stderr, "Ouster OS-1-128 3 frames\n");
      const auto clouds = ouster_frames(os_pcap, ouster / "OS-1-128_v2.3.0_1024x10.json");
      const auto poses = cloud_io::read_kitti_poses((ouster / "OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt").string());
      if (clouds.size() == 3 && poses.size() == 3) {
        auto r = run_pairs("ouster_os1_3", clouds, {{0, 1}, {1, 2}, {0, 2}}, pair_levels(), repeats, out, manifest);
        json truth = json::array();
        for (auto [i, j] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {0, 2}}) {
          truth.push_back(to_json(poses[static_cast<size_t>(i)].inverse() * poses[static_cast<size_t>(j)]));
        }
        r["truth_pairs"] = truth;
        results["datasets"].push_back(r);
      } else {
        results["missing"].push_back(os_pcap.string() + " (decoded " + std::to_string(clouds.size()) + " frames, " +
                                     std::to_string(poses.size()) + " poses; expected 3 and 3)");
      }
    } else {
      results["missing"].push_back(os_pcap.string());
    }
    const fs::path kitti = real / "kitti_raw_5frames";
    if (fs::exists(kitti / "0000000000.bin")) {
      std::fprintf(stderr, "KITTI 5 frames\n");
      std::vector<std::vector<Eigen::Vector3d>> clouds;
      for (int i = 0; i < 5; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%010d.bin", i);
        clouds.push_back(range_filtered(cloud_io::read_kitti_bin((kitti / name).string()), 2.0, 100));
      }
      results["datasets"].push_back(
          run_pairs("kitti_raw_5", clouds, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 4}}, {2.0, 1.0, 0.5}, repeats, out, manifest));
    } else {
      results["missing"].push_back((kitti / "0000000000.bin").string());
    }
  }

  std::vector<SimCase> cases;
  {
    SimCase smooth{"sim_straight_smooth", {}};
    smooth.config.odometry_scale = 1.01;
    cases.push_back(smooth);
    SimCase featured{"sim_straight_cantilevers", {}};
    featured.config.odometry_scale = 1.01;
    featured.config.feature_spacing_m = 50.0;  // catenary cantilevers, the usual high-speed spacing
    featured.config.bracket_spacing_m = 10.0;
    featured.config.seed = 19;
    cases.push_back(featured);
    SimCase rich{"sim_straight_feature_rich", {}};
    rich.config.odometry_scale = 1.01;
    rich.config.feature_spacing_m = 1.0;  // the degeneracy test's feature-rich tunnel
    rich.config.bracket_spacing_m = 0.2;
    rich.config.seed = 23;
    cases.push_back(rich);
    SimCase curve{"sim_curve_r5000_cantilevers", featured.config};
    curve.config.curve_radius_m = 5000.0;  // the tightest curve of a 300 km/h line
    curve.config.joint_spacing_m = 12.0;   // construction joints of a cast-in-place lining
    curve.config.seed = 29;
    cases.push_back(curve);
  }
  if (smoke) cases.resize(1);
  for (const auto& c : cases) {
    std::fprintf(stderr, "simulated %s, %d frames\n", c.name.c_str(), sim_frames);
    results["datasets"].push_back(run_sim(c, sim_frames, ego_config, out, manifest));
  }
  std::ofstream(out / "manifest.json") << manifest.dump(1) << "\n";
  std::ofstream(out / "results_cpp.json") << results.dump(1) << "\n";
  std::fprintf(stderr, "wrote %s\n", (out / "results_cpp.json").c_str());
  return 0;
}
