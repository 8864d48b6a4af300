// The ego_motion section of host.yaml (host/README.md lists every key).
#include "common/config.hpp"
#include "host/ego_motion/ego_motion.hpp"

namespace tg::ego {

EgoMotionConfig parse_ego_motion_config(config::Node& n) {
  EgoMotionConfig c;
  c.registration_voxel_m = n.number("registration_voxel_m", {0.05, 2.0, "m"}, c.registration_voxel_m);
  c.map_voxel_m = n.number("map_voxel_m", {0.02, 1.0, "m"}, c.map_voxel_m);
  c.level_voxels_m = n.numbers("level_voxels_m", 0, {0.1, 5.0, "m"}, c.level_voxels_m);
  if (c.level_voxels_m.empty() || c.level_voxels_m.size() > 4) {
    throw config::Error(n.key_path("level_voxels_m"), std::to_string(c.level_voxels_m.size()) + " levels",
                        "1 to 4 voxel sizes, coarse to fine");
  }
  for (size_t i = 1; i < c.level_voxels_m.size(); ++i) {
    if (c.level_voxels_m[i] > c.level_voxels_m[i - 1]) {
      throw config::Error(n.key_path("level_voxels_m"), std::to_string(c.level_voxels_m[i]), "sizes from coarse to fine");
    }
  }
  c.map_keyframes = static_cast<int>(n.integer("map_keyframes", {1, 100}, c.map_keyframes));
  c.keyframe_spacing_m = n.number("keyframe_spacing_m", {0.0, 50.0, "m"}, c.keyframe_spacing_m);
  c.keyframe_rotation_deg = n.number("keyframe_rotation_deg", {0.1, 90.0, "deg"}, c.keyframe_rotation_deg);
  c.min_inlier_fraction = n.number("min_inlier_fraction", {0.0, 1.0}, c.min_inlier_fraction);
  c.max_rms_m = n.number("max_rms_m", {0.001, 10.0, "m"}, c.max_rms_m);
  c.max_correction_m = n.number("max_correction_m", {0.001, 100.0, "m"}, c.max_correction_m);
  c.max_rotation_correction_deg =
      n.number("max_rotation_correction_deg", {0.01, 45.0, "deg"}, c.max_rotation_correction_deg);
  c.restart_after_failures = static_cast<int>(n.integer("restart_after_failures", {1, 1000}, c.restart_after_failures));
  c.max_scan_gap_s = n.number("max_scan_gap_s", {0.05, 60.0, "s"}, c.max_scan_gap_s);
  c.deskew = n.boolean("deskew", c.deskew);
  c.rails_prior = n.boolean("rails_prior", c.rails_prior);
  c.rotation_rate_decay = n.number("rotation_rate_decay", {0.0, 1.0}, c.rotation_rate_decay);
  c.same_instant_s = n.number("same_instant_s", {0.0, 0.05, "s"}, c.same_instant_s);
  c.velocity_baseline_s = n.number("velocity_baseline_s", {0.0, 2.0, "s"}, c.velocity_baseline_s);
  c.registration.max_iterations = static_cast<int>(n.integer("max_iterations", {1, 100}, c.registration.max_iterations));
  c.registration.robust_chi2 = n.number("robust_chi2", {0.5, 1000.0}, c.registration.robust_chi2);
  c.registration.use_degeneracy = n.boolean("degeneracy_check", c.registration.use_degeneracy);
  c.registration.degeneracy.lever_m = n.number("degeneracy_lever_m", {0.1, 1000.0, "m"}, c.registration.degeneracy.lever_m);
  c.registration.degeneracy.min_eigen_ratio =
      n.number("degeneracy_min_eigen_ratio", {0.0, 1.0}, c.registration.degeneracy.min_eigen_ratio);
  c.voxel.min_points = static_cast<int>(n.integer("voxel_min_points", {3, 1000}, c.voxel.min_points));
  c.voxel.floor_sigma_m = n.number("voxel_floor_sigma_m", {0.001, 1.0, "m"}, c.voxel.floor_sigma_m);
  c.voxel.extended_sigma_m = n.number("voxel_extended_sigma_m", {0.001, 10.0, "m"}, c.voxel.extended_sigma_m);
  c.voxel.extended_weight = n.number("voxel_extended_weight", {0.0, 1.0}, c.voxel.extended_weight);
  n.finish();
  return c;
}

}  // namespace tg::ego
