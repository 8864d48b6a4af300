#include "host/ego_motion/deskew.hpp"

namespace tg::ego {

void deskew(std::vector<Eigen::Vector3d>& points_m, const std::vector<int32_t>& dt_ns, const Vector6d& velocity) {
  const Eigen::Vector3d omega = velocity.head<3>();
  const Eigen::Vector3d v = velocity.tail<3>();
  for (size_t i = 0; i < points_m.size() && i < dt_ns.size(); ++i) {
    const double dt = static_cast<double>(dt_ns[i]) * 1e-9;
    // The vehicle at the point's time is exp(dt * xi) from the vehicle at the reference time; the
    // rotation over one frame is small enough for first order.
    auto& p = points_m[i];
    p += dt * (omega.cross(p) + v);
  }
}

}  // namespace tg::ego
