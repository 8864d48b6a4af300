#include "host/ego_motion/registration.hpp"

#include <cmath>

namespace tg::ego {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

struct Linearisation {
  Matrix6d H = Matrix6d::Zero();  // world-aligned axes centred on the scan origin
  Vector6d b = Vector6d::Zero();
  double error = 0;
  int inliers = 0;
  double plane_sq_m2 = 0;
};

// Perturbation: q' = exp(omega) (q - t) + t + v, i.e. rotations about the scan origin on world
// axes. why: about the world origin, kilometres away, H would mix rotation and translation badly.
Linearisation linearise(const std::vector<Eigen::Vector3d>& source, const GaussianVoxelMap& map, const Eigen::Isometry3d& T,
                        double robust_chi2) {
  Linearisation l;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  Eigen::Matrix3d Htt = Eigen::Matrix3d::Zero(), Hrt = Eigen::Matrix3d::Zero(), Hrr = Eigen::Matrix3d::Zero();
  Eigen::Vector3d br = Eigen::Vector3d::Zero(), bt = Eigen::Vector3d::Zero();
  for (const auto& p : source) {
    const Eigen::Vector3d a = R * p;
    const Eigen::Vector3d q = a + t;
    const VoxelGaussian* g = map.lookup(q);
    if (!g) continue;
    const Eigen::Vector3d r = q - g->mean_m;
    const Eigen::Vector3d Or = g->information * r;
    const double e = r.dot(Or);
    // Geman-McClure: rho(e) = c e / (c + e), weight rho'(e) = (c / (c + e))^2.
    const double k = robust_chi2 / (robust_chi2 + e);
    const double w = k * k;
    l.error += robust_chi2 * e / (robust_chi2 + e);
    if (e < robust_chi2) {
      ++l.inliers;
      const double d = g->normal.dot(r);
      l.plane_sq_m2 += d * d;
    }
    // J = [-[a]x, I]: dq/domega = -[a]x, dq/dv = I.
    const Eigen::Matrix3d A = skew(a);
    const Eigen::Matrix3d wO = w * g->information;
    const Eigen::Matrix3d AwO = A * wO;  // = -(J_r)^T (w Omega)
    Htt += wO;
    Hrt += AwO;
    Hrr += AwO * A.transpose();
    bt += w * Or;
    br += w * a.cross(Or);
  }
  l.H.topLeftCorner<3, 3>() = Hrr;
  l.H.topRightCorner<3, 3>() = Hrt;
  l.H.bottomLeftCorner<3, 3>() = Hrt.transpose();
  l.H.bottomRightCorner<3, 3>() = Htt;
  l.b.head<3>() = br;
  l.b.tail<3>() = bt;
  return l;
}

// H and b expressed on the scan's own axes (rotate both blocks by R).
void to_scan_axes(const Eigen::Matrix3d& R, Matrix6d& H, Vector6d& b) {
  Matrix6d Rb = Matrix6d::Zero();
  Rb.topLeftCorner<3, 3>() = R;
  Rb.bottomRightCorner<3, 3>() = R;
  H = Rb.transpose() * H * Rb;
  b = Rb.transpose() * b;
}

}  // namespace

RegistrationResult align(const std::vector<Eigen::Vector3d>& source, const std::vector<const GaussianVoxelMap*>& levels,
                         const Eigen::Isometry3d& initial, const RegistrationConfig& config) {
  RegistrationResult result;
  result.points = static_cast<int>(source.size());
  Eigen::Isometry3d T = initial;
  DegeneracyConfig plain = config.degeneracy;
  if (!config.use_degeneracy) plain.min_eigen_ratio = 0;
  for (size_t level = 0; level < levels.size(); ++level) {
    const bool finest = level + 1 == levels.size();
    bool converged = false;
    for (int it = 0; it < config.max_iterations && !converged; ++it) {
      Linearisation l = linearise(source, *levels[level], T, config.robust_chi2);
      ++result.iterations;
      if (l.inliers < 6) break;  // nothing to register against
      // The degeneracy of a Hessian does not depend on the axes it is written in, so analyse and
      // solve on world-aligned axes; the result is rotated to the scan's axes at the end.
      const Degeneracy d = analyse_degeneracy(l.H, plain);
      const Vector6d delta = observed_step(d, l.H, l.b, plain);
      if (!delta.allFinite()) break;
      const Eigen::Vector3d omega = delta.head<3>();
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      if (omega.norm() > 0) step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
      T.linear() = step.linear() * T.linear();
      T.translation() += delta.tail<3>();
      converged = omega.norm() < config.rotation_eps_rad && delta.tail<3>().norm() < config.translation_eps_m;
    }
    if (finest) result.converged = converged;
  }
  // The final linearisation at the solution: Hessian, score, inliers (one more pass, no step).
  Linearisation l = linearise(source, *levels.back(), T, config.robust_chi2);
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  to_scan_axes(T.linear(), l.H, l.b);
  result.T_target_source = T;
  result.H = l.H;
  result.b = l.b;
  result.error = l.error;
  result.inliers = l.inliers;
  result.rms_point_to_plane_m = l.inliers > 0 ? std::sqrt(l.plane_sq_m2 / l.inliers) : 0.0;
  result.degeneracy = analyse_degeneracy(l.H, config.degeneracy);
  return result;
}

}  // namespace tg::ego
