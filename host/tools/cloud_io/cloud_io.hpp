// Readers of the point-cloud files of the real data sets (../shared/data/real, see PROVENANCE.md):
// binary PCD (x y z [intensity], float32), KITTI velodyne .bin (float32 x y z intensity), KITTI pose
// files (one 3x4 row-major matrix a line) and 4x4 matrix text files. Errors are exceptions naming the
// file and what was wrong.
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace tg::cloud_io {

struct Cloud {
  std::vector<Eigen::Vector3d> xyz_m;
  std::vector<float> intensity;  // same length, or empty
};

Cloud read_pcd(const std::string& path);          // DATA binary, float32 x y z (+ any float32 fields)
Cloud read_kitti_bin(const std::string& path);    // float32 x y z intensity records
std::vector<Eigen::Isometry3d> read_kitti_poses(const std::string& path);
Eigen::Isometry3d read_matrix4(const std::string& path);  // 16 numbers, row-major

// Translation (m) and rotation (deg) of the difference between two transforms.
struct PoseError {
  double translation_m;
  double rotation_deg;
};
PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference);

}  // namespace tg::cloud_io
