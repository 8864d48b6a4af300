#include "host/tools/eval/truth.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace tg::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double angle_deg(const Eigen::Vector2d& centre, double y, double z) { return std::atan2(z - centre.y(), y - centre.x()) * kRadToDeg; }

// Distance of a cross-section point from the polygon's boundary.
double boundary_distance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d e = poly[i] - poly[j];
    const double t = std::clamp((p - poly[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (poly[j] + t * e - p).norm());
  }
  return best;
}

}  // namespace

TruthModel::TruthModel(const sim::TunnelWorld& world, const sim::ConstantSpeedMotion& motion, envelope::EnvelopeConfig envelope)
    : world_(world), motion_(motion), envelope_config_(envelope), working_(envelope), posed_(std::move(envelope)) {
  // The detection width: the angular span of the antennas' contours about the arch centre.
  width_min_deg_ = std::numeric_limits<double>::infinity();
  width_max_deg_ = -width_min_deg_;
  if (!world_.section().arcs.empty()) {
    const Eigen::Vector2d c = world_.section().arcs.front().centre;
    for (size_t a = 1; a < envelope_config_.actuators.size(); ++a) {
      for (const auto& v : envelope_config_.actuators[a].contour_m) {
        width_min_deg_ = std::min(width_min_deg_, angle_deg(c, v.x(), v.y()));
        width_max_deg_ = std::max(width_max_deg_, angle_deg(c, v.x(), v.y()));
      }
    }
  }
  if (!std::isfinite(width_min_deg_)) width_min_deg_ = width_max_deg_ = 0;
}

double TruthModel::width_arc_m() const {
  if (world_.section().arcs.empty()) return 0;
  return (width_max_deg_ - width_min_deg_) / kRadToDeg * world_.section().arcs.front().radius_m;
}

TruthObstacle TruthModel::describe(const sim::Obstacle& o) const {
  TruthObstacle t;
  t.id = o.id;
  t.kind = o.kind;
  t.obstacle_class = sim::obstacle_class(o.kind);
  t.s_min_m = o.s_min();
  t.s_max_m = o.s_max();
  o.for_each_part([&](const sim::Primitive& p) { t.parts.push_back(p); });
  const auto& poly = world_.section_polygon();
  const bool has_arch = !world_.section().arcs.empty();
  const sim::ContourArc arch = has_arch ? world_.section().arcs.front() : sim::ContourArc{{0, 0}, 0, 0, 0};

  // The part inside the tunnel (for a recess: the space behind the lining it opens), from samples.
  std::vector<Eigen::Vector3d> inside;
  std::vector<double> weight;
  constexpr int kPerPart = 1728;  // 12^3
  for (const auto& p : t.parts) {
    const bool recess = p.shape == sim::ObstacleShape::kRecess;
    t.recess = t.recess || recess;
    const auto samples = sim::volume_samples(p, kPerPart);
    const double w = sim::volume_m3(p) / static_cast<double>(samples.size());
    for (const auto& q : samples) {
      if (sim::inside_section(poly, {q.y(), q.z()}) == recess) continue;
      inside.push_back(q);
      weight.push_back(w);
    }
  }
  double total = 0;
  for (size_t i = 0; i < inside.size(); ++i) {
    total += weight[i];
    t.centroid_m += weight[i] * inside[i];
  }
  t.volume_m3 = total;
  if (total > 0) t.centroid_m /= total;

  // Surface points: fine enough (1 mm on a bolt, 4 mm on a 2 m tube) that extents and heights are
  // right to a millimetre.
  std::vector<Eigen::Vector3d> visible;  // those inside the tunnel
  struct Keyed {
    int64_t y, z;
    double s;
  };
  std::vector<Keyed> keyed;
  for (const auto& p : t.parts) {
    const double longest = p.shape == sim::ObstacleShape::kCylinder ? std::max((p.p1 - p.p0).norm(), 2 * p.radius_m)
                           : p.shape == sim::ObstacleShape::kArchBand ? 1.0
                                                                       : 2 * p.half_extent_m.maxCoeff();
    const double spacing = p.shape == sim::ObstacleShape::kArchBand ? 0.01 : std::clamp(longest / 100.0, 0.001, 0.004);
    for (const auto& q : sim::surface_samples(p, spacing)) {
      if (sim::inside_section(poly, {q.y(), q.z()}) != t.recess) visible.push_back(q);
      keyed.push_back({std::llround(q.y() / 0.002), std::llround(q.z() / 0.002), q.x()});
    }
  }
  // The profile: per cross-section position, each run of chainage it occupies (gaps up to the coarsest
  // sampling along the track, 0.5 m on a band, are one run).
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) { return std::tie(a.y, a.z, a.s) < std::tie(b.y, b.z, b.s); });
  for (size_t i = 0; i < keyed.size();) {
    size_t j = i + 1;
    while (j < keyed.size() && keyed[j].y == keyed[i].y && keyed[j].z == keyed[i].z && keyed[j].s - keyed[j - 1].s <= 0.55) ++j;
    const Eigen::Vector2d yz(keyed[i].y * 0.002, keyed[i].z * 0.002);
    const auto c = working_.clearance(yz);
    t.profile.push_back({yz, keyed[i].s, keyed[j - 1].s, c.plain_m, c.actuator});
    i = j;
  }

  // Extent of the visible part: along the solid's own axes when it is one box or bar, else along
  // the principal axes of its volume.
  Eigen::Matrix3d axes;
  if (t.parts.size() == 1 && t.parts[0].shape != sim::ObstacleShape::kArchBand) {
    axes = sim::primitive_axes(t.parts[0]);
  } else {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < inside.size(); ++i) cov += weight[i] * (inside[i] - t.centroid_m) * (inside[i] - t.centroid_m).transpose();
    axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  }
  if (!visible.empty()) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (const auto& q : visible) {
      const Eigen::Vector3d a = axes.transpose() * (q - t.centroid_m);
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(a);
    }
    t.size_m = hi - lo;
    std::sort(t.size_m.data(), t.size_m.data() + 3, std::greater<>());
  }
  t.width_m = t.size_m.minCoeff();
  t.compact = t.size_m.maxCoeff() <= 1.0;

  // How far it stands out of the lining, and where on the arch it is.
  t.angle_min_deg = std::numeric_limits<double>::infinity();
  t.angle_max_deg = -t.angle_min_deg;
  for (const auto& q : visible) {
    double depth;
    const double a = angle_deg(arch.centre, q.y(), q.z());
    if (has_arch && a >= arch.start_rad * kRadToDeg && a <= arch.end_rad * kRadToDeg) {
      depth = arch.radius_m - std::hypot(q.y() - arch.centre.x(), q.z() - arch.centre.y());
    } else {
      depth = boundary_distance(poly, {q.y(), q.z()});
    }
    t.protrusion_m = std::max(t.protrusion_m, depth);
    t.angle_min_deg = std::min(t.angle_min_deg, a);
    t.angle_max_deg = std::max(t.angle_max_deg, a);
  }
  if (t.recess) t.protrusion_m = 0;
  t.in_detection_width = !visible.empty() && t.angle_max_deg >= width_min_deg_ && t.angle_min_deg <= width_max_deg_;

  t.clearance_working_m = std::numeric_limits<double>::infinity();
  for (const auto& q : t.profile) {
    if (q.clearance_working_m < t.clearance_working_m) {
      t.clearance_working_m = q.clearance_working_m;
      t.actuator_working = q.actuator_working;
    }
  }
  return t;
}

std::vector<const TruthObstacle*> TruthModel::obstacles_near(double s_lo, double s_hi, std::vector<const TruthObstacle*>* fresh) {
  std::vector<const TruthObstacle*> out;
  for (const auto& o : world_.obstacles_between(s_lo, s_hi)) {
    auto it = known_.find(o.id);
    if (it == known_.end()) {
      it = known_.emplace(o.id, Known{std::make_unique<TruthObstacle>(describe(o)), {}, false, {}}).first;
      if (fresh) fresh->push_back(it->second.truth.get());
    }
    out.push_back(it->second.truth.get());
  }
  return out;
}

void TruthModel::forget_before(double s) {
  for (auto it = known_.begin(); it != known_.end();) it = it->second.truth->s_max_m < s ? known_.erase(it) : std::next(it);
}

TruthSample TruthModel::sample(int64_t t_ns, const std::array<int32_t, 4>& retraction_mm, bool arm_known, int direction) {
  TruthSample s;
  s.t_ns = t_ns;
  s.chainage_m = motion_.chainage_at(t_ns);
  s.velocity_m_s = motion_.velocity_at(t_ns);
  s.direction = direction >= 0 ? 1 : -1;
  s.retraction_mm = retraction_mm;
  s.arm_known = arm_known;
  posed_.set_retraction_mm(retraction_mm);
  const auto& env = envelope_config_;
  const sim::Alignment& align = world_.alignment();
  for (const TruthObstacle* o : obstacles_near(s.chainage_m - 20.0, s.chainage_m + 30.0)) {
    Known& k = known_.at(o->id);
    ObstacleState st;
    st.id = o->id;
    st.distance_ahead_m = std::numeric_limits<double>::infinity();
    double zone = std::numeric_limits<double>::infinity(), zone_now = zone, arm = zone;
    int zone_act = -1, arm_act = -1;
    // Chainage relative to the vehicle stands for vehicle x: on a curve of R >= 5000 m they differ
    // by x^3 / 6R^2, 0.05 mm at 20 m; and alongside the arm the track frame is the vehicle frame.
    const double near = s.direction > 0 ? env.arm_front_x_m + env.zone_near_m : env.arm_rear_x_m - env.zone_far_m;
    const double far = s.direction > 0 ? env.arm_front_x_m + env.zone_far_m : env.arm_rear_x_m - env.zone_near_m;
    for (size_t i = 0; i < o->profile.size(); ++i) {
      const auto& q = o->profile[i];
      const double lo = q.s_min_m - s.chainage_m, hi = q.s_max_m - s.chainage_m;
      const double ahead = s.direction > 0 ? lo - env.arm_front_x_m : env.arm_rear_x_m - hi;
      st.distance_ahead_m = std::min(st.distance_ahead_m, ahead);
      if (q.clearance_working_m < env.margin_m) st.threat_ahead_m = std::min(st.threat_ahead_m, ahead);
      const bool in_zone = hi >= near && lo <= far;
      const bool at_arm = hi >= env.arm_rear_x_m && lo <= env.arm_front_x_m;
      if (!in_zone && !at_arm) continue;
      // The clearance at the arm's pose, per profile point, is computed again only when the arm moved.
      if (!k.posed_valid || k.posed_for != retraction_mm) {
        k.posed_clearance.assign(o->profile.size(), NAN);
        k.posed_for = retraction_mm;
        k.posed_valid = true;
      }
      double& now = k.posed_clearance[i];
      if (std::isnan(now)) now = posed_.clearance(q.yz_m).plain_m;
      if (in_zone) {
        if (q.clearance_working_m < zone) zone = q.clearance_working_m, zone_act = q.actuator_working;
        zone_now = std::min(zone_now, now);
      }
      if (at_arm && now < arm) arm = now, arm_act = posed_.clearance(q.yz_m).actuator;
    }
    st.in_zone = std::isfinite(zone);
    st.clearance_zone_m = st.in_zone ? zone : 0.0;
    st.clearance_zone_now_m = st.in_zone ? zone_now : 0.0;
    st.at_arm = std::isfinite(arm);
    st.clearance_arm_m = st.at_arm ? arm : 0.0;
    st.actuator = st.in_zone ? zone_act : st.at_arm ? arm_act : o->actuator_working;
    st.centroid_vehicle_m = align.local_from_track(s.chainage_m, o->centroid_m);
    s.obstacles.push_back(st);
  }
  return s;
}

}  // namespace tg::eval
