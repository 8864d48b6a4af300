// Obstacles of each requirement class built from a few numbers, the way a tunnel engineer describes
// them (where on the lining, how big), for scenario files and the random generator alike. Every
// builder places its solids against the given cross-section's arch (its first arc) or side walls.
// Angles are about the arch centre, counter-clockwise from +y (left) looking towards increasing
// chainage: 0 deg = left springing, 90 deg = crown over the tunnel centre (~67 deg over this track).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "firmware/sim/primitives.hpp"

namespace tg::sim {

struct CrossSection;

// A bracket, plate (box) or a bolt / screw (round) standing out of the arch.
struct RaisedObjectSpec {
  double chainage_m = 0;
  double angle_deg = 67;
  double along_m = 0.01;    // extent along the track (box), m
  double across_m = 0.01;   // extent across, along the arch (box) or diameter (round), m
  double height_m = 0.06;   // how far it stands out of the lining, m
  bool round = false;
};
Obstacle make_raised_object(const CrossSection& section, const RaisedObjectSpec& spec);

// A special cable fixed to the arch by clips, sagging between them towards the tunnel axis.
struct CableSpec {
  double from_chainage_m = 0, to_chainage_m = 10;
  double angle_deg = 67, to_angle_deg = 67;  // may drift across the arch along its length
  double diameter_m = 0.02;
  double standoff_m = 0.0;       // gap between lining and cable at a clip, m
  double clip_spacing_m = 1.0;
  double sag_m = 0.01;           // extra distance from the lining midway between clips, m
};
Obstacle make_cable(const CrossSection& section, const CableSpec& spec);

// A catenary frame (cantilever): base plate on the vault, a drop tube, a horizontal arm over the
// track, a brace and a hanger.
struct CantileverSpec {
  double chainage_m = 0;
  double base_angle_deg = 62;    // base plate on the arch (62 deg: 0.5 m left of this track)
  double arm_z_m = 6.6;          // height of the horizontal arm above rail top
  double arm_end_y_m = -0.3;     // where the arm ends, over the track
  double tube_diameter_m = 0.06;
};
Obstacle make_cantilever(const CrossSection& section, const CantileverSpec& spec);

// An anchor section of the contact line: contact and messenger wire rise from their running height
// to an anchor on the arch, with an insulator and the anchor bracket at the far end.
struct AnchorSpec {
  double from_chainage_m = 0;
  double length_m = 30;            // along the track, from running height to the anchor
  double start_y_m = 0.2;          // lateral position of the wires at running height
  double contact_z_m = 5.3, messenger_z_m = 5.9;
  double anchor_angle_deg = 48;    // anchor bracket on the arch
  double wire_diameter_m = 0.014;
};
Obstacle make_anchor_section(const CrossSection& section, const AnchorSpec& spec);

// A change of cross-section: the lining stands inwards by depth_m over part of the arch, reached by
// ramps (ramp_m 0: a step).
struct TransitionSpec {
  double from_chainage_m = 0;
  double ramp_m = 2.0;
  double length_m = 10.0;          // at full depth, between the ramps
  double depth_m = 0.05;
  double from_angle_deg = 40, to_angle_deg = 100;
};
Obstacle make_transition(const CrossSection& section, const TransitionSpec& spec);

// A niche (refuge or equipment recess) in a side wall.
struct NicheSpec {
  double chainage_m = 0;         // centre
  double length_m = 1.5, height_m = 2.0, depth_m = 1.0;
  double bottom_z_m = 0.3;
  bool left = true;
};
Obstacle make_niche(const CrossSection& section, const NicheSpec& spec);

// Do two obstacles' solids intersect by more than tol_m? (Recesses may hold solids; two recesses
// may not meet.) Sample-based, exact to a few millimetres.
bool obstacles_overlap(const Obstacle& a, const Obstacle& b, double tol_m = 0.001);
// The reason an obstacle cannot be part of this tunnel (no part of it inside the tunnel), if any.
std::optional<std::string> obstacle_problem(const Obstacle& o, const std::vector<Eigen::Vector2d>& section_polygon);

}  // namespace tg::sim
