// Features of each cluster: what the decision and the operator need to know about an obstacle.
// Position (centroid, PCA box, where in the cross-section the arm will meet it, how far ahead along the
// path, its chainage span), size and volume (obb.hpp), how far it stands out of the lining, its
// clearance to the envelope (robust: a low quantile, not the single nearest point, which range noise
// sets), and its class from geometry:
//   cable               long along the track, thin, lying along the lining
//   anchor section      long along the track and leaving the lining (the wires rise to the anchor), one
//                       wire or several side by side
//   cross-section change the lining itself reaching into the envelope: not proud of the local lining
//                       model, or only the lining's noise (every seed lining_noise or lining_surface,
//                       spatial_filter.hpp)
//   catenary frame      larger than a bracket (> compact_max_m), not long along the track
//   raised object       compact, standing out of the lining (bolt, bracket, plate)
// and then from context (classify_chains): fragments in a row along the track make a cable or an anchor
// section, wide fragments side by side across the section a catenary frame, or a part of an anchor
// section when one of them lies beside it.
// Pure.
#pragma once

#include <span>
#include <vector>

#include "host/cluster/euclidean_cluster.hpp"
#include "host/cluster/spatial_filter.hpp"
#include "host/densify/dense_window.hpp"
#include "host/envelope/sweep.hpp"
#include "host/features/obstacle.hpp"

namespace tg::config {
class Node;
}

namespace tg::features {

struct FeatureConfig {
  double clearance_quantile = 0.05;   // the clearance reported is this quantile of the points' ...
  int clearance_rank = 1;             // ... but never lower than this rank (0 = the nearest point)
  double long_m = 0.8;                // cable / anchor section: at least this long along the track ...
  double elongation = 5.0;            // ... and this many times longer than wide
  double thin_m = 0.08;               // ... and at most this wide across
  double slope = 0.03;                // anchor wires leave the lining at more than this (m per m)
  double compact_max_m = 0.25;        // raised objects are no larger than this
  double lining_like_m = 0.015;       // a cluster whose median stands less than this out of the lining is the lining ...
  double lining_intrusion_share = 0.99;  // ... when at least this share of its seeds lie inside the margin (1: every seed)
  double flat_spread = 1.5;           // clearances spread (robust sigma) within this many noise sigmas: one surface
  double front_quantile = 0.1;        // a compact object's face: this quantile of its points' distance ahead (describe.cpp)
  double shadow_reach_m = 0.4;        // blended returns beyond a raised object are its own up to this far (absorb_blend_shadows)
  int stray_points = 5;               // a cluster of at most this many points ... (absorb_strays)
  double stray_reach_m = 0.5;         // ... this near a wire or a frame, within its span, is a part of it (0: never)
  double patch_gap_m = 0.6;           // patches of the lining this near along the track are one change of cross-section (merge_lining_patches; 0: never)
  double chain_gap_m = 0.6;           // fragments of one cable: at most this far apart along the track (classify_chains) ...
  double chain_offset_m = 0.04;       // ... and this near in the cross-section ...
  double chain_turn = 0.25;           // ... plus this much per metre of gap (an anchor wire rises)
};

FeatureConfig parse_feature_config(config::Node& node);

struct Context {
  std::span<const densify::DensePoint> map;
  std::span<const envelope::ZonePoint> zone;
  std::span<const cluster::Candidate> candidates;  // the clustered points index these
  const envelope::SweptEnvelope* envelope = nullptr;
  double chainage_m = 0;        // of the vehicle origin at the map's time
  double curvature_per_m = 0;   // of the predicted path
};

// One obstacle per cluster, in cluster order; the clusters are described on `threads` workers
// (common/parallel.hpp: the same obstacles for any number).
std::vector<Obstacle> describe(const cluster::Clusters& clusters, const Context& context, const FeatureConfig& config,
                               int threads = 1);

// A cable or a wire far ahead is seen as a row of short fragments (a few points each, 0.1-0.4 m
// long), each of which alone looks like a bolt or a frame part. Thin fragments (across <= thin_m) that
// follow one another along the track (gaps <= chain_gap_m) at the same place in the cross-section
// (within chain_offset_m + chain_turn x the gap) form a chain; a chain at least long_m long is a cable,
// or an anchor section when its height above the lining changes by more than `slope` per metre, and
// each fragment takes that class (chain_gap_m 0: never). A catenary frame far ahead is a few wide
// fragments side by side across the section at one chainage, each alone like a bracket: a group of
// them spread over more than 0.5 m of the section is a frame, and so is a "raised object" of any width
// beside a frame (its span along the track within 0.15 m of the frame's, within 1.2 m across: the
// end of a thin tube). But an anchor's wires near the anchor point diverge across the section: a
// group of wide fragments with one of them beside an anchor section (as near), and a "raised object"
// beside one, are parts of the anchor section. Only the class changes: what the decision uses
// (clearances, profiles, spans) stays as each fragment's own.
void classify_chains(std::vector<Obstacle>& obstacles, const FeatureConfig& config);

// The beams meet the lining at a grazing angle, and the part of a beam's footprint that misses an
// object lands on the lining tens of centimetres behind it: returns blending the two lie on the beam
// between them, beyond the object and nearer the lining than its top. A few of them make a small
// cluster of their own 0.1-0.4 m beyond it, which was reported as an obstacle of its own, up to 27 cm
// from any real one. Such a shadow is absorbed by the raised object that casts it: its profile
// points, points and span go to the object, whose position, size and class stay its own, so the
// decision plans against every point it had before, and the operator sees one obstacle. A shadow: a
// raised object with fewer points, beside the same actuator, no nearer the envelope (so the object's
// clearance stands), no higher than its top (+ 1 cm), in its cross-section position (within its
// height + 5 cm), beginning where it ends and at most shadow_reach_m beyond (along the direction of
// travel; 0: never). In place, order kept.
void absorb_blend_shadows(std::vector<Obstacle>& obstacles, double shadow_reach_m);

// The same beside a wire or a frame: where the beams meet an anchor's wires and the lining behind
// them less than a return separation (0.5 m) apart, the blends lie on the beams between the two, and
// three of them beside an anchor's wires, 0.32 m from them and 12 cm inside the envelope, were
// reported as an obstacle of their own (a false alarm while the anchor itself alarmed). So a stray (at
// most stray_points points) within the span along the track of a cable, an anchor section or a
// catenary frame (classify_chains has run), of the same direction and actuator, no nearer the envelope
// than it (so its clearance stands), and with a profile point within stray_reach_m of that obstacle's
// own profile in the cross-section (not the strays it has taken), is absorbed by the largest such
// obstacle, as a shadow is: its points, profile and span go to it, so the decision plans against
// every point it had before. In place, order kept.
void absorb_strays(std::vector<Obstacle>& obstacles, int stray_points, double stray_reach_m);

// A thin raised object's nearest part is its top, which few beams meet: the nearest of its points
// lies short of it, and its clearance (a low quantile of its points') was on the unsafe side by 23-29
// mm in the median cycle for 5-10 mm bolts. describe() estimates that top from the spread of the
// points' heights (describe.cpp, sampled_tip; for objects narrower than the beams' footprint, of at
// least clearance_rank + 3 points, whose robust nearest point is no deeper inside the plain envelope
// than the margin, on a lining modelled there that lies beyond the margin). A raised object whose top
// so estimated lies nearer than its clearance takes it once its class is final (classify_chains has
// run: a cable's or a wire's fragments are thin "raised objects" until then, and taken before it they
// put cables at 1.4 cm instead of 1.1): its clearances (at the working position, at the
// arm's pose) move by the difference, its centre (half its height out of the lining) by half of it,
// and the top joins its profile (first), so that the decision plans against it. Its height and volume
// stay as measured (the height is what the decision's notice compares; a thin object's width across,
// measured 2-5 times its own through the beams' footprint, sets the volume's error). In place, order
// kept.
void extend_thin_tops(std::vector<Obstacle>& obstacles);

// A change of cross-section near the margin is seen as a scatter of patches of the lining, each a
// cluster of its own: on a generated run (seed 505) a transition 25 mm inside the margin was 750
// obstacles a cycle, the decision planned a retraction for hundreds of distinct sets of them, and a
// cycle took 2.6 s instead of 0.1 (the host's commands went stale); the operator saw 750 boxes for one
// change. So the patches (class cross-section change, classify_chains has run) of one direction and
// actuator whose spans along the track come within patch_gap_m of one another (joined pairwise, a
// chain of them) are one change: they join the one nearest the envelope (then the nearest ahead),
// which keeps its position and size and takes their points, profile, span and nearest distance ahead,
// so the decision plans against every point it had before. Its profile is then one point per
// kProfileCell_m square (cover_section), the patches' own in order of their clearance, nearest first.
// Its clearances (at the working position, at the arm's pose) are the clearance_quantile of the
// patches' own (of fewer than 1 / clearance_quantile patches, the least): the least of hundreds of
// patches of one surface is its noise's extreme. In place, order kept (patch_gap_m 0: never).
void merge_lining_patches(std::vector<Obstacle>& obstacles, const FeatureConfig& config);

// A retracted arm is nearest what the working zone does not watch. A catenary frame's upper part
// lies near the working envelope (an obstacle); its lower tubes lie in the retraction corridors (the
// blockers, clustered from the corridors' points). With antenna 2 retracted 1.75 m for a frame, the
// "now" clearance reported was that of the part the arm had left (1.1-1.6 m), while a tube lay 0.25 m
// from it. So an obstacle's clearance_now_m becomes the least of its own and of every blocker of the
// same direction whose span along the track comes within reach_m of its own: what the arm is nearest
// at that chainage now. It never rises; the clearance at the working position, and everything the
// decision uses, stay as they were. blockers' clearance_now_m must be set (detect_obstacles does).
void include_corridor_parts(std::vector<Obstacle>& obstacles, const std::vector<Obstacle>& blockers, double reach_m);

// A cluster's profile (what the decision plans a retraction against): one point of every
// kProfileCell_m square of the cross-section that holds any, the first of the square in the order
// given (nearest the envelope first, for an obstacle), appended to profile. Every point of the
// cluster then lies within the square's diagonal (28 mm) of a profile point, less than the margin and
// clearance allowance a plan keeps (30 + 20 mm); a fixed number of samples (48, as before) left
// gaps of 10 cm and more along a catenary frame's tubes, which a plan could have posed an antenna in.
void cover_section(std::span<const Eigen::Vector2f> yz_m, std::vector<Eigen::Vector2f>& profile);

}  // namespace tg::features
