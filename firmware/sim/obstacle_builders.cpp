#include "firmware/sim/obstacle_builders.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "firmware/sim/tunnel_world.hpp"

namespace tg::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kEmbed_m = 0.005;  // round bars reach this far into the lining, so no gap shows at their base

const ContourArc& arch(const CrossSection& s) {
  if (s.arcs.empty()) throw std::invalid_argument("the cross-section has no arch to place obstacles on");
  return s.arcs.front();
}

Eigen::Vector2d radial(double angle_deg) { return {std::cos(angle_deg * kDegToRad), std::sin(angle_deg * kDegToRad)}; }

// Point on (or radius_offset inside) the arch at an angle, in (y, z).
Eigen::Vector2d on_arch(const ContourArc& a, double angle_deg, double inward_m = 0.0) {
  return a.centre + (a.radius_m - inward_m) * radial(angle_deg);
}

Primitive cylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double diameter_m, bool cap0 = true,
                   bool cap1 = true) {
  Primitive c;
  c.shape = ObstacleShape::kCylinder;
  c.p0 = p0;
  c.p1 = p1;
  c.radius_m = 0.5 * diameter_m;
  c.cap0 = cap0;
  c.cap1 = cap1;
  return c;
}

// A straight bar split into pieces of at most max_piece_m, so that the chainage index stays tight.
void add_bar(std::vector<Primitive>& out, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double diameter_m,
             double max_piece_m = 2.0) {
  const int n = std::max(1, static_cast<int>(std::ceil((p1 - p0).norm() / max_piece_m)));
  for (int i = 0; i < n; ++i) {
    out.push_back(cylinder(p0 + (p1 - p0) * i / n, p0 + (p1 - p0) * (i + 1) / n, diameter_m, i == 0, i == n - 1));
  }
}

// A box standing on the arch: local x along the track, y along the arch, z out of the lining.
Primitive box_on_arch(const ContourArc& a, double chainage_m, double angle_deg, double along_m, double across_m,
                      double height_m) {
  Primitive b;
  b.shape = ObstacleShape::kBox;
  const Eigen::Vector2d u = radial(angle_deg);
  // Its base face touches the arch at its middle (across a 0.15 m bracket the arch departs by 0.4 mm).
  b.half_extent_m = 0.5 * Eigen::Vector3d(along_m, across_m, height_m);
  const Eigen::Vector2d yz = a.centre + (a.radius_m - 0.5 * height_m) * u;
  b.centre = {chainage_m, yz.x(), yz.y()};
  // Roll about x so that the box's +z points inwards: Rx(roll) maps (0,0,1) to (0, -sin r, cos r) = -u.
  b.roll_rad = std::atan2(u.x(), -u.y());
  return b;
}

// Moves the first primitive into the obstacle itself and the rest into more_parts.
Obstacle assemble(std::string kind, std::vector<Primitive> parts, uint8_t reflectivity) {
  Obstacle o;
  static_cast<Primitive&>(o) = parts.front();
  o.kind = std::move(kind);
  o.reflectivity = reflectivity;
  o.more_parts.assign(parts.begin() + 1, parts.end());
  return o;
}

}  // namespace

Obstacle make_raised_object(const CrossSection& section, const RaisedObjectSpec& s) {
  const ContourArc& a = arch(section);
  if (!s.round) {
    return assemble("raised_object", {box_on_arch(a, s.chainage_m, s.angle_deg, s.along_m, s.across_m, s.height_m)}, 150);
  }
  const Eigen::Vector2d base = on_arch(a, s.angle_deg, -kEmbed_m), tip = on_arch(a, s.angle_deg, s.height_m);
  return assemble("raised_object",
                  {cylinder({s.chainage_m, base.x(), base.y()}, {s.chainage_m, tip.x(), tip.y()}, s.across_m)}, 170);
}

Obstacle make_cable(const CrossSection& section, const CableSpec& s) {
  const ContourArc& a = arch(section);
  const double length = s.to_chainage_m - s.from_chainage_m;
  const int clips = std::max(1, static_cast<int>(std::ceil(length / s.clip_spacing_m)));
  const int per_span = std::max(2, static_cast<int>(std::ceil(length / clips / 0.25)));
  const int n = clips * per_span;
  std::vector<Eigen::Vector3d> axis;
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    const double u = static_cast<double>(i % per_span) / per_span;  // position within a span between clips
    const double sag = s.sag_m * 4.0 * u * (1.0 - u);
    const double angle = s.angle_deg + f * (s.to_angle_deg - s.angle_deg);
    const Eigen::Vector2d yz = on_arch(a, angle, s.standoff_m + 0.5 * s.diameter_m + sag);
    axis.emplace_back(s.from_chainage_m + f * length, yz.x(), yz.y());
  }
  std::vector<Primitive> parts;
  for (int i = 0; i < n; ++i) parts.push_back(cylinder(axis[i], axis[i + 1], s.diameter_m, i == 0, i == n - 1));
  return assemble("cable", std::move(parts), 60);
}

Obstacle make_cantilever(const CrossSection& section, const CantileverSpec& s) {
  const ContourArc& a = arch(section);
  std::vector<Primitive> parts;
  const double plate_h = 0.1;
  parts.push_back(box_on_arch(a, s.chainage_m, s.base_angle_deg, 0.25, 0.35, plate_h));
  const Eigen::Vector2d base = on_arch(a, s.base_angle_deg, plate_h);
  const double x = s.chainage_m, d = s.tube_diameter_m;
  // Drop tube from the plate straight down to the arm, then the arm across to the track.
  add_bar(parts, {x, base.x(), base.y()}, {x, base.x(), s.arm_z_m}, d);
  add_bar(parts, {x, base.x() + 0.5 * d, s.arm_z_m}, {x, s.arm_end_y_m, s.arm_z_m}, d);
  // Brace from the lining, further towards the crown, to the middle of the arm.
  const double brace_angle = s.base_angle_deg + 14.0;
  const Eigen::Vector2d brace_top = on_arch(a, brace_angle, -kEmbed_m);
  const double mid_y = 0.5 * (base.x() + s.arm_end_y_m);
  add_bar(parts, {x, brace_top.x(), brace_top.y()}, {x, mid_y, s.arm_z_m + 0.5 * d}, 0.8 * d);
  // Hanger for the messenger wire at the arm's end.
  add_bar(parts, {x, s.arm_end_y_m + 0.05, s.arm_z_m - 0.5 * d}, {x, s.arm_end_y_m + 0.05, s.arm_z_m - 0.35}, 0.03);
  return assemble("catenary_frame", std::move(parts), 120);
}

Obstacle make_anchor_section(const CrossSection& section, const AnchorSpec& s) {
  const ContourArc& a = arch(section);
  std::vector<Primitive> parts;
  const double bracket_h = 0.2, insulator_len = 0.8;
  const double x_end = s.from_chainage_m + s.length_m;
  parts.push_back(box_on_arch(a, x_end, s.anchor_angle_deg, 0.3, 0.3, bracket_h));
  const Eigen::Vector2d anchor = on_arch(a, s.anchor_angle_deg, bracket_h);
  const Eigen::Vector3d anchor_point(x_end - 0.15, anchor.x(), anchor.y());
  for (double z0 : {s.contact_z_m, s.messenger_z_m}) {
    const Eigen::Vector3d start(s.from_chainage_m, s.start_y_m, z0);
    const Eigen::Vector3d dir = (anchor_point - start).normalized();
    const Eigen::Vector3d insulator_start = anchor_point - insulator_len * dir;
    add_bar(parts, start, insulator_start, s.wire_diameter_m);
    parts.push_back(cylinder(insulator_start, anchor_point, 0.1));
  }
  return assemble("anchor_section", std::move(parts), 110);
}

Obstacle make_transition(const CrossSection& section, const TransitionSpec& s) {
  const ContourArc& a = arch(section);
  std::vector<Primitive> parts;
  auto piece = [&](double s0, double s1, double d0, double d1) {
    Primitive p;
    p.shape = ObstacleShape::kArchBand;
    p.band.centre = a.centre;
    p.band.lining_radius_m = a.radius_m;
    p.band.start_rad = s.from_angle_deg * kDegToRad;
    p.band.end_rad = s.to_angle_deg * kDegToRad;
    p.band.s_start_m = s0;
    p.band.s_end_m = s1;
    p.band.depth_start_m = d0;
    p.band.depth_end_m = d1;
    parts.push_back(p);
  };
  double at = s.from_chainage_m;
  if (s.ramp_m > 0) {
    piece(at, at + s.ramp_m, 0.0, s.depth_m);
    at += s.ramp_m;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(s.length_m / 2.0)));
  for (int i = 0; i < n; ++i) piece(at + s.length_m * i / n, at + s.length_m * (i + 1) / n, s.depth_m, s.depth_m);
  at += s.length_m;
  if (s.ramp_m > 0) piece(at, at + s.ramp_m, s.depth_m, 0.0);
  if (s.ramp_m <= 0) {
    parts.front().band.face_at_start = true;
    parts.back().band.face_at_end = true;
  }
  return assemble("cross_section_change", std::move(parts), 40);
}

Obstacle make_niche(const CrossSection& section, const NicheSpec& s) {
  const auto poly = section_polygon(section);
  // The wall's lateral position over the niche's height on that side of the tunnel.
  double wall_in = INFINITY, wall_out = -INFINITY;
  const double sign = s.left ? 1.0 : -1.0;
  for (int k = 0; k <= 20; ++k) {
    const double z = s.bottom_z_m + s.height_m * k / 20.0;
    double extreme = -INFINITY;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const auto& p = poly[i];
      const auto& q = poly[j];
      if ((p.y() > z) == (q.y() > z)) continue;
      const double y = p.x() + (z - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
      extreme = std::max(extreme, sign * y);
    }
    wall_in = std::min(wall_in, extreme);
    wall_out = std::max(wall_out, extreme);
  }
  if (!std::isfinite(wall_in)) throw std::invalid_argument("no side wall at the niche's height");
  Primitive r;
  r.shape = ObstacleShape::kRecess;
  const double inner = wall_in - 0.05, outer = wall_out + s.depth_m;
  r.centre = {s.chainage_m, sign * 0.5 * (inner + outer), s.bottom_z_m + 0.5 * s.height_m};
  r.half_extent_m = 0.5 * Eigen::Vector3d(s.length_m, outer - inner, s.height_m);
  return assemble("cross_section_change", {r}, 40);
}

bool obstacles_overlap(const Obstacle& a, const Obstacle& b, double tol_m) {
  if (a.s_max() < b.s_min() || b.s_max() < a.s_min()) return false;
  bool hit = false;
  a.for_each_part([&](const Primitive& pa) {
    b.for_each_part([&](const Primitive& pb) {
      if (hit || pa.s_max() < pb.s_min() || pb.s_max() < pa.s_min()) return;
      const bool ra = pa.shape == ObstacleShape::kRecess, rb = pb.shape == ObstacleShape::kRecess;
      if (ra != rb) return;  // a solid inside a niche is allowed
      auto inside = [tol_m](const Primitive& x, const Primitive& y) {
        const double spacing = std::clamp(0.25 * std::min({x.shape == ObstacleShape::kCylinder ? 2 * x.radius_m : 1.0,
                                                           x.half_extent_m.minCoeff() > 0 ? 2 * x.half_extent_m.minCoeff() : 1.0}),
                                          0.002, 0.02);
        for (const auto& p : surface_samples(x, spacing))
          if (signed_distance(y, p) < -tol_m) return true;
        return false;
      };
      hit = inside(pa, pb) || inside(pb, pa);
    });
  });
  return hit;
}

std::optional<std::string> obstacle_problem(const Obstacle& o, const std::vector<Eigen::Vector2d>& polygon) {
  bool any_inside = false, any_solid = false;
  o.for_each_part([&](const Primitive& p) {
    if (p.shape == ObstacleShape::kRecess) {
      // A recess must open onto the tunnel: part of its box inside, part behind the lining.
      bool in = false, out = false;
      for (const auto& q : volume_samples(p, 512)) (inside_section(polygon, {q.y(), q.z()}) ? in : out) = true;
      if (in && out) any_inside = true;
      return;
    }
    any_solid = true;
    for (const auto& q : volume_samples(p, 512)) {
      if (inside_section(polygon, {q.y(), q.z()})) {
        any_inside = true;
        return;
      }
    }
  });
  if (!any_inside) {
    return any_solid ? std::string("no part of it is inside the tunnel (it lies behind the lining)")
                     : std::string("the recess does not open onto the tunnel");
  }
  return std::nullopt;
}

}  // namespace tg::sim
