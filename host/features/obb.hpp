// Shape of a cluster: the oriented bounding box by principal component analysis (as the reference
// system does), and a volume estimate that is not the box's.
//
// A box over-estimates a round bar by 4 / pi (27 %), and a LiDAR sees only the side of an object that
// faces it, so the box's depth is half what it should be. The estimator here therefore
//  - measures the object in a frame fixed to the lining when it stands on it: its height is how far
//    its top stands out of the lining (the base is the lining, which the points do not show), its two
//    other extents lie in the lining's plane, the longer first;
//  - looks at the cross-section perpendicular to the object's main axis (the long axis of a bar or
//    cable; the lining normal for a compact object such as a bolt) and calls it round when the points
//    lie on the ellipse inscribed in the box rather than spread to its corners;
//  - returns extents product x pi / 4 for a round cross-section, x 1 for a rectangular one.
// Pure.
#pragma once

#include <Eigen/Geometry>

#include <span>
#include <vector>

namespace tg::features {

struct OrientedBox {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();      // centre of the box (not the centroid)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();      // columns: unit axes, right-handed, largest extent first
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();      // edge lengths along the axes, largest first
  double volume_m3() const { return extent_m.prod(); }
  Eigen::Quaterniond rotation() const { return Eigen::Quaterniond(axes); }  // frame <- box
};

// The points that decide the min/max box in every frame: the vertices of their convex hull (qhull),
// a few dozen of a lining patch's thousands. Every point when there are few, or when they are flat
// (no 3D hull). The box search below evaluates ~200 frames, each over these points only.
std::vector<Eigen::Vector3d> box_support(std::span<const Eigen::Vector3d> points_m);

// PCA box: axes from the covariance's eigenvectors, extents from the points' span along them.
OrientedBox pca_box(std::span<const Eigen::Vector3d> points_m);
// The PCA box, then turned by small rotations while it gets smaller (PCA's axes are a few degrees off
// when two spreads are alike, e.g. a 12 x 10 cm cross-section). What the pipeline reports.
// support_m: box_support(points_m), or points_m itself (the same box, slower).
OrientedBox fit_box(std::span<const Eigen::Vector3d> points_m, std::span<const Eigen::Vector3d> support_m);

struct VolumeEstimate {
  double volume_m3 = 0;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();  // extents used (frame below), largest first
  bool round = false;                                  // cross-section judged round
};

// Volume of an object from its points. lining_normal (unit, pointing out of the lining towards the
// tunnel axis) and height_m (its top's height above the lining) are given when the object stands on
// the lining; without them (normal zero) the fitted box is the frame. support_m as for fit_box.
VolumeEstimate estimate_volume(std::span<const Eigen::Vector3d> points_m, std::span<const Eigen::Vector3d> support_m,
                               const Eigen::Vector3d& lining_normal, double height_m);

// The cross-section test alone: (u, v) points in a plane, centred on the box of extents (w, h).
bool round_cross_section(std::span<const Eigen::Vector2d> uv, double w_m, double h_m);

}  // namespace tg::features
