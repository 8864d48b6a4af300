#include "host/features/describe.hpp"

#include <tg/obstacle.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_set>

#include "common/config.hpp"
#include "common/parallel.hpp"
#include "common/select.hpp"

namespace tg::features {
namespace {

// The rank a robust low quantile of n values takes: max(rank, quantile * n), at most n - 1.
size_t robust_rank(size_t n, double quantile, int rank) {
  return std::min(n - 1, std::max(static_cast<size_t>(std::max(0, rank)), static_cast<size_t>(quantile * static_cast<double>(n))));
}
// The k-th smallest value, k = robust_rank: one noisy point must not set the clearance.
double low_quantile(std::vector<double>& v, double quantile, int rank) {
  return kth_smallest(std::span<double>(v), robust_rank(v.size(), quantile, rank));
}

// The k-th largest value, k = robust_rank (an object's top: one stray return must not set it).
double high_quantile(std::vector<double> v, double quantile, int rank) {
  return kth_smallest(std::span<double>(v), v.size() - 1 - robust_rank(v.size(), quantile, rank));
}

double median(std::vector<double> v) { return kth_smallest(std::span<double>(v), v.size() / 2); }

// Least-squares slope of y along x from the sums of n samples (x, y): 0 when x hardly varies.
double slope_of(double n, double sum_x, double sum_x2, double sum_y, double sum_xy) {
  const double var_x = sum_x2 / n - (sum_x / n) * (sum_x / n);
  return var_x > 1e-6 ? (sum_xy / n - (sum_x / n) * (sum_y / n)) / var_x : 0.0;
}

double quantile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return kth_smallest(std::span<double>(v), k);
}

// Where a compact object standing on the lining is, in track coordinates relative to its points' mean
// (along the track, then the cross-section): the centre of its volume, not of the points, which show
// only part of it.
//  - Out of the lining: the lining (each point's foot, proud_m behind it) plus half its height; its
//    lower part is not watched (the band) and its far side not seen, so the points sit near its top.
//    The height of a thin object is its most proud point: a blended return (below) is always less
//    proud than the surface it blends, and the range noise across the lining is a quarter of the range
//    noise (the beams graze the lining at about 14 degrees), so the top is under-estimated, rarely
//    over. A wider one shows a top of its own: the median of that top (compact_shape).
//  - Along the track: the beams run nearly along the track, and a thin object's returns blend with the
//    lining behind it (a 5 cm footprint on a 1 cm bolt), which puts them further along the beam, up to
//    tens of centimetres; none come nearer than its face. So its face is a low quantile of the
//    distance ahead, and its centre half a thickness further; the thickness along the track is not
//    measurable through that spread and is taken as its width across (round or square footprint), at
//    most the points' own span. Only for objects narrower than kBlendWidth (the beams' footprint a
//    few metres ahead): a wider one returns pure echoes, whose noise is even about its surface, and a
//    low quantile of those lies before its face (a catenary frame's tube was reported 7 cm before it);
//    its face and its top are told apart instead, and the top measures its thickness (compact_shape).
// Its volume follows from the same measures: height (to its top) x width across x that thickness,
// x pi / 4 for a round footprint. The box of the points instead takes the blended returns' spread
// along the track for its thickness (several times a bolt's) and the watched part for its height.
constexpr double kBlendWidth = 0.03;
struct CompactShape {
  double along_m, normal_m;               // centre minus the points' mean: along the track (ahead), out of the lining
  double height_m, across_m, thickness_m;  // its extents: out of the lining, across, along the track
  std::optional<bool> round;              // its footprint, when its face tells (compact_shape)
};
// across_m: each point's position across the track (and the lining normal).
CompactShape compact_shape(const std::vector<double>& ahead_m, const std::vector<double>& proud_m, const std::vector<double>& across_m,
                           double sigma_m, double front_quantile) {
  const auto [across_lo, across_hi] = std::minmax_element(across_m.begin(), across_m.end());
  const double width_m = *across_hi - *across_lo, middle_m = 0.5 * (*across_hi + *across_lo);
  double height_m = *std::max_element(proud_m.begin(), proud_m.end());
  double mean_ahead = 0, mean_proud = 0;
  for (double a : ahead_m) mean_ahead += a;
  for (double p : proud_m) mean_proud += p;
  mean_ahead /= static_cast<double>(ahead_m.size());
  mean_proud /= static_cast<double>(proud_m.size());
  constexpr double kTopQuantile = 0.9;
  constexpr double kRoundCurve = 0.085;  // half the curve of a round face (above), in widths
  if (width_m >= kBlendWidth) {
    // Pure echoes, from its face (the beams meet it nearly head-on) and its top (at a grazing angle,
    // spread evenly along the track from the face to its back edge, which no edge hides from a sensor
    // further out of the lining). The top's points are those within the spread of the highest; the
    // face is the median distance ahead of the others, the thickness along the track the top's reach
    // behind the face (a high quantile, scaled to the whole of an even spread), the centre half of it
    // behind the face. From the points' mean, which the face dominates, a 10 cm bracket's centre came
    // out 3 cm before it.
    const double top_band = std::max(2.0 * sigma_m, 0.01);
    std::vector<double> face, top, top_proud;
    // Its footprint: a round one's face curves away from the sensor towards its sides (the points
    // across the outer halves lie 0.17 of its width further ahead than those across the middle, on
    // average), a square one's is straight.
    double inner_sum = 0, outer_sum = 0;
    size_t inner_n = 0, outer_n = 0;
    for (size_t k = 0; k < ahead_m.size(); ++k) {
      if (proud_m[k] >= height_m - top_band) {
        top.push_back(ahead_m[k]);
        top_proud.push_back(proud_m[k]);
        continue;
      }
      face.push_back(ahead_m[k]);
      const bool inner = std::abs(across_m[k] - middle_m) < 0.25 * width_m;
      (inner ? inner_sum : outer_sum) += ahead_m[k];
      ++(inner ? inner_n : outer_n);
    }
    constexpr size_t kMinSide = 4;
    if (top.size() < kMinSide || face.size() < kMinSide) return {0.0, 0.5 * height_m - mean_proud, height_m, width_m, width_m, {}};
    std::optional<bool> round;
    if (inner_n >= kMinSide && outer_n >= kMinSide) {
      round = outer_sum / static_cast<double>(outer_n) - inner_sum / static_cast<double>(inner_n) > kRoundCurve * width_m;
    }
    // Its height: the top's median, not its highest point, which the top's spread (1-2 cm in a dense
    // map of 10 frames) lifts: a 14 cm bracket measured 15-16 cm.
    height_m = median(top_proud);
    const double front = median(face);
    const double span = quantile(ahead_m, 1.0) - front;
    const double thickness = std::clamp((quantile(top, kTopQuantile) - front) / kTopQuantile, 0.0, std::max(0.0, span));
    return {front + 0.5 * thickness - mean_ahead, 0.5 * height_m - mean_proud, height_m, width_m, thickness, round};
  }
  const double front = quantile(ahead_m, front_quantile);
  const double span = quantile(ahead_m, 1.0) - front;
  const double thickness = std::min(width_m, span);
  return {front + 0.5 * thickness - mean_ahead, 0.5 * height_m - mean_proud, height_m, width_m, thickness, {}};
}

constexpr double kPi = 3.14159265358979323846;

// A thin object (a bolt, a screw) is seen as a few points scattered over the part of it that the
// zone watches, up to its top, and few beams meet that top: 10 m ahead a 5 mm bolt collects about one
// point per 10-frame window, and the tip of a 10 mm bolt 100 mm proud was 20-40 mm nearer the antenna
// than the nearest of its points (its clearance 23 mm on the unsafe side in the median cycle). For n
// points spread evenly over its height, the k-th nearest (0 = the nearest) lies (k + 1) / (n + 1) of
// that height from its top, and the spread from it to the farthest (n - k - 1) / (n + 1) of it: the
// top's unbiased estimate is the k-th nearest's clearance less (k + 1) / (n - k - 1) of that spread
// (for k = 0 the minimum-variance unbiased estimate of a uniform distribution's end). n > k + 1.
double sampled_tip(double kth_nearest_m, double spread_m, size_t n, size_t k) {
  return kth_nearest_m - static_cast<double>(k + 1) * spread_m / static_cast<double>(n - k - 1);
}

// Unit normal of the lining at a cross-section point, pointing towards the watched contours: minus the
// gradient of their signed distance (finite differences).
Eigen::Vector2d towards_envelope(const envelope::SweptEnvelope& env, const Eigen::Vector2d& yz) {
  constexpr double h = 0.005;
  const double gy = env.exact(yz + Eigen::Vector2d(h, 0)).distance_m - env.exact(yz - Eigen::Vector2d(h, 0)).distance_m;
  const double gz = env.exact(yz + Eigen::Vector2d(0, h)).distance_m - env.exact(yz - Eigen::Vector2d(0, h)).distance_m;
  const Eigen::Vector2d g(-gy, -gz);
  return g.norm() > 1e-9 ? Eigen::Vector2d(g.normalized()) : Eigen::Vector2d::Zero();
}

// The lining itself reaching into the envelope; see classify(). intruding: its seeds inside the
// margin (all but lining_intrusion_share of them). Not proud of the local lining model,
// or made only of the lining's noise (lining_only: every seed is lining_noise or a surface point,
// the spatial filter's marks for points out of the lining's model by less than a band seed must,
// where it lies beyond the margin or is one plain surface inside it). A transition 42 mm from an
// antenna, its surface's 1 cm noise putting a scatter of its points inside the 30 mm margin about
// 20 mm out of its model, was reported in hundreds of fragments a cycle, each alone a bolt or, long
// along the track, a cable (16 % of its reports carried its class); far ahead a narrowing inside the
// margin is a scatter of fragments of a few points, whose median stood 16-30 mm out of the lining
// (its noise's near tail), reported as raised objects and frames 2 cm too near and held there by the
// tracker. Every seed, not most: a bolt's blends with the lining near its foot are like the
// lining's noise, and so are most of a cable's points when it lies near the margin (with "most" a
// cable's reports kept their class 52 % of the time, against 87 %).
// Not beside the arm's mast (actuator 0): the lining is a metre and more from it, no change of
// cross-section comes that near without meeting the antennas first, and the filter's "lining" there
// is whatever is there (the anchor's wires were reported as cross-section changes).
bool lining_patch(bool intruding, double proud_median_m, bool lining_only, int actuator, const FeatureConfig& c) {
  return intruding && (proud_median_m < c.lining_like_m || lining_only) && actuator != 0;
}

// patch: lining_patch() of the cluster.
int8_t classify(const Obstacle& o, double along_m, double across_m, double slope, bool patch, const FeatureConfig& c) {
  // The lining itself reaching into the envelope, however little of it a cluster holds: far ahead a
  // change of cross-section is seen as a scatter of small patches.
  if (patch) return tg::obstacle::CLASS_CROSS_SECTION_CHANGE;
  if (along_m >= c.long_m && along_m >= c.elongation * across_m) {
    const bool rises = std::abs(slope) > c.slope;
    // Long along the track and leaving the lining: an anchor's wires, however many side by side (no
    // frame is long along the track).
    if (rises) return tg::obstacle::CLASS_ANCHOR_SECTION;
    if (across_m <= c.thin_m) return tg::obstacle::CLASS_CABLE;
  }
  if (o.box.extent_m[0] > c.compact_max_m) return tg::obstacle::CLASS_CATENARY_FRAME;
  return tg::obstacle::CLASS_RAISED_OBJECT;
}

}  // namespace

FeatureConfig parse_feature_config(config::Node& n) {
  FeatureConfig c;
  c.clearance_quantile = n.number("clearance_quantile", {0, 0.5}, c.clearance_quantile);
  c.clearance_rank = static_cast<int>(n.integer("clearance_rank", {0, 100}, c.clearance_rank));
  c.long_m = n.number("long_m", {0.05, 50, "m"}, c.long_m);
  c.elongation = n.number("elongation", {1, 1000}, c.elongation);
  c.thin_m = n.number("thin_m", {0.001, 2, "m"}, c.thin_m);
  c.slope = n.number("slope", {0, 10, "m/m"}, c.slope);
  c.compact_max_m = n.number("compact_max_m", {0.01, 10, "m"}, c.compact_max_m);
  c.lining_like_m = n.number("lining_like_m", {0, 0.5, "m"}, c.lining_like_m);
  c.lining_intrusion_share = n.number("lining_intrusion_share", {0.5, 1}, c.lining_intrusion_share);
  c.flat_spread = n.number("flat_spread", {0, 10}, c.flat_spread);
  c.front_quantile = n.number("front_quantile", {0, 0.5}, c.front_quantile);
  c.shadow_reach_m = n.number("shadow_reach_m", {0, 2, "m"}, c.shadow_reach_m);
  c.stray_points = static_cast<int>(n.integer("stray_points", {0, 100}, c.stray_points));
  c.stray_reach_m = n.number("stray_reach_m", {0, 2, "m"}, c.stray_reach_m);
  c.patch_gap_m = n.number("patch_gap_m", {0, 5, "m"}, c.patch_gap_m);
  c.chain_gap_m = n.number("chain_gap_m", {0, 5, "m"}, c.chain_gap_m);
  c.chain_offset_m = n.number("chain_offset_m", {0, 0.5, "m"}, c.chain_offset_m);
  c.chain_turn = n.number("chain_turn", {0, 2, "m/m"}, c.chain_turn);
  n.finish();
  return c;
}

namespace {

// One worker's buffers, reused from cluster to cluster.
struct Scratch {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<double> clearance, clearance_now, proud, sigma, seed_proud, ahead_of, across_of;
  std::vector<double> placed_proud;  // proud of the points that place it (aligned with xyz and ahead_of)
  std::vector<double> placed_clearance_now;  // ... and their clearances at the arm's pose
  std::vector<double> lining_of;  // a thin object's points' lining clearances (its top, below)
  std::vector<Eigen::Vector2f> section_yz;
};

Obstacle describe_one(std::span<const uint32_t> members, const Context& ctx, const FeatureConfig& cfg, Scratch& scratch) {
  auto& [xyz, clearance, clearance_now, proud, sigma, seed_proud, ahead_of, across_of, placed_proud, placed_clearance_now, lining_of,
         section_yz] = scratch;
  Obstacle o;
  o.points = static_cast<int>(members.size());
  xyz.clear();
  clearance.clear();
  clearance_now.clear();
  proud.clear();
  sigma.clear();
  seed_proud.clear();
  ahead_of.clear();
  placed_proud.clear();
  placed_clearance_now.clear();
  // Approach-long evidence (densify::kEvidenceSlot) tells how near the object comes (its clearances,
  // its height, its profile), not where it is or how big: kept for up to 15 s, it has drifted along
  // the track with the odometry's scale error (0.5 % of 10 m is 5 cm), and with it the mixed 1 km's
  // position went 2.1 -> 2.9 cm and volumes grew several times. Those come from the window's own
  // frames where they hold a few of its points; from all of them where they do not.
  constexpr size_t kPlacingPoints = 3;
  size_t window_points = 0;
  for (uint32_t m : members) window_points += ctx.map[ctx.zone[ctx.candidates[m].zone_index].index].frame_slot != densify::kEvidenceSlot;
  const bool place_by_window = window_points >= kPlacingPoints;
  double s_lo = INFINITY, s_hi = -INFINITY, ahead = INFINITY;
  double sy = 0, sz = 0, ss = 0;
  // Least-squares slope of the height above the lining along the track (anchor wires rise).
  double sum_s = 0, sum_s2 = 0, sum_h = 0, sum_sh = 0;
  int dir_sum = 0;
  size_t lining_absent = 0;  // points beside faces looking away from the lining
  size_t lining_nominal = 0;  // points whose lining is the nominal gap, not a model
  size_t seeds = 0, noise_seeds = 0;  // its seeds, and those only the lining's noise carried inside the margin
  size_t intrusion_seeds = 0;         // ... and those inside the margin
  size_t lining_seeds = 0;            // ... and those within the lining's noise of its model (lining_noise or surface)
  bool surfaced = false;              // some of its points stand for the lining's model inside the margin (not lining_noise)
  std::array<int, 4> per_actuator{};
  std::vector<std::pair<float, Eigen::Vector2f>> section;  // (clearance, y z)
  std::vector<std::pair<float, Eigen::Vector2f>> placed_section;  // ... of the points that place it
  for (size_t k = 0; k < members.size(); ++k) {
    // A cluster's points lie scattered over the map's 470,000 (7 MB): fetched a few ahead, the
    // features of a change of cross-section took 9 % less.
    constexpr size_t kAhead = 8;
    if (k + kAhead < members.size()) __builtin_prefetch(&ctx.map[ctx.zone[ctx.candidates[members[k + kAhead]].zone_index].index]);
    const uint32_t m = members[k];
    const auto& cand = ctx.candidates[m];
    const auto& z = ctx.zone[cand.zone_index];
    const bool places = !place_by_window || ctx.map[z.index].frame_slot != densify::kEvidenceSlot;
    // A point on the lining, within its noise of the lining's model, stands for the lining there: the
    // clearance of a surface is not that of its noise's near tail. A transition 49 mm from the
    // antennas (beyond the margin: lining_noise) was reported at 25 mm in every cycle; narrowings
    // inside the margin (lining_surface) 2.3 cm too near in the median cycle of sections_load. Not
    // beside the mast (actuator 0), where the filter's "lining" is whatever is there.
    const bool beside_lining = cand.actuator != 0;
    const bool surface = cand.lining_surface && !cand.lining_noise && beside_lining;
    surfaced = surfaced || surface;
    const double noise_m = surface                               ? cand.surface_clearance_m - cand.clearance_m
                           : cand.lining_noise && beside_lining ? cand.proud_m
                                                                 : 0.0;
    clearance.push_back(cand.clearance_m + noise_m);
    clearance_now.push_back(ctx.envelope->clearance_now_m(z.y_m, z.z_m) + noise_m);
    proud.push_back(cand.proud_m);
    if (cand.seed) seed_proud.push_back(cand.proud_m);
    sigma.push_back(cand.lining_sigma_m);
    if (cand.seed) {
      intrusion_seeds += cand.intrusion;
      ++seeds;
      noise_seeds += cand.lining_noise;
      lining_seeds += cand.lining_noise || surface;
    }
    lining_nominal += cand.lining_nominal;
    section.emplace_back(clearance.back(), Eigen::Vector2f(z.y_m, z.z_m));
    if (!places) continue;
    xyz.push_back(ctx.map[z.index].xyz_m.cast<double>());
    placed_proud.push_back(cand.proud_m);
    placed_clearance_now.push_back(clearance_now.back());
    placed_section.push_back(section.back());
    s_lo = std::min(s_lo, static_cast<double>(z.s_m));
    s_hi = std::max(s_hi, static_cast<double>(z.s_m));
    ahead = std::min(ahead, static_cast<double>(z.ahead_m));
    ahead_of.push_back(z.ahead_m);
    sy += z.y_m;
    sz += z.z_m;
    ss += z.s_m;
    sum_s += z.s_m;
    sum_s2 += static_cast<double>(z.s_m) * z.s_m;
    const double height_here = cand.proud_m;
    sum_h += height_here;
    sum_sh += z.s_m * height_here;
    dir_sum += z.direction;
    lining_absent += cand.lining_absent;
    ++per_actuator[static_cast<size_t>(std::clamp<int>(cand.actuator, 0, 3))];
  }
  const double n = static_cast<double>(xyz.size());
  // Its cross-section, nearest points first: the k-th nearest for a thin object's top, and the profile.
  std::sort(section.begin(), section.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::sort(placed_section.begin(), placed_section.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Evidence only ever brings an obstacle nearer: a clearance, a top, taken with it and without it,
  // is the nearer of the two. Its returns are of the obstacle's upper part (they stand out of the lining
  // as seeds do, cluster::Candidate::evidence), so with them a bolt's points no longer spread evenly
  // over its height, and the top's extrapolation (sampled_tip) came out short: seed 106's 8 mm bolt,
  // warned 6.8 m ahead without evidence, went unwarned.
  const bool with_evidence = placed_section.size() < section.size();
  const size_t placed_k = robust_rank(placed_section.size(), cfg.clearance_quantile, cfg.clearance_rank);
  o.direction = static_cast<int8_t>(dir_sum >= 0 ? 1 : -1);
  o.actuator = static_cast<int>(std::max_element(per_actuator.begin(), per_actuator.end()) - per_actuator.begin());
  o.min_m = o.max_m = xyz.front();
  for (const auto& p : xyz) {
    o.centroid_m += p;
    o.min_m = o.min_m.cwiseMin(p);
    o.max_m = o.max_m.cwiseMax(p);
  }
  o.centroid_m /= n;
  o.lateral_m = sy / n;
  o.vertical_m = sz / n;
  o.distance_ahead_m = ahead;
  o.chainage_near_m = ctx.chainage_m + s_lo;
  o.chainage_far_m = ctx.chainage_m + s_hi;
  o.chainage_m = ctx.chainage_m + ss / n;
  // A cluster whose clearances spread no more than the range noise is one surface at one distance
  // (the lining standing inwards, a face parallel to the envelope): its median is the unbiased
  // estimate. Otherwise the nearest part counts: a low quantile, which noise biases low (safe side).
  // Not where its points stand for the lining's model inside the margin: the model has no noise to
  // average, and a spread within the noise's is a ramp, whose nearest end counts.
  const double noise_m = median(sigma);
  const double centre_m = median(clearance);
  std::vector<double> dev;
  for (double c : clearance) dev.push_back(std::abs(c - centre_m));
  const bool flat = !surfaced && clearance.size() >= 30 && 1.4826 * median(dev) <= cfg.flat_spread * noise_m;
  if (flat) {
    o.clearance_m = centre_m;
    o.clearance_now_m = median(clearance_now);
  } else {
    o.clearance_m = low_quantile(clearance, cfg.clearance_quantile, cfg.clearance_rank);
    o.clearance_now_m = low_quantile(clearance_now, cfg.clearance_quantile, cfg.clearance_rank);
    if (with_evidence) {
      o.clearance_m = std::min(o.clearance_m, static_cast<double>(placed_section[placed_k].first));
      o.clearance_now_m = std::min(o.clearance_now_m, low_quantile(placed_clearance_now, cfg.clearance_quantile, cfg.clearance_rank));
    }
  }
  // Its top: the most proud of its points (the same robust quantile as the clearance).
  const double top_m = high_quantile(proud, cfg.clearance_quantile, cfg.clearance_rank);
  o.height_m = std::max(0.0, top_m);
  // The lining's normal at the obstacle (vehicle frame: the path's heading turns it on a curve).
  const Eigen::Vector2d n_yz = towards_envelope(*ctx.envelope, {o.lateral_m, o.vertical_m});
  const double heading = ctx.curvature_per_m * (ss / n);
  const Eigen::Vector3d normal = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0, n_yz.x(), n_yz.y());
  const double proud_median = median(seed_proud.empty() ? proud : seed_proud);
  // Inside the margin but for a few seeds in a thousand: a deep transition's surface over a whole
  // antenna's width near the arm, 28,000 points, had 16 seeds in the band (the lining's roughness and
  // joints at its edges) and was reported as a catenary frame or an anchor section, in 85 % of its
  // points, through the features' costly fits (cycles up to 1.6 s).
  const bool intruding = static_cast<double>(intrusion_seeds) >= cfg.lining_intrusion_share * static_cast<double>(seeds);
  // Most of it beside faces that look at the lining: its height and shape are measured from a lining.
  const bool lining_modelled = 2 * lining_absent < xyz.size();
  const bool on_lining = (!intruding || proud_median >= cfg.lining_like_m) && lining_modelled;
  VolumeEstimate shape;
  const bool noise_only = seeds > 0 && noise_seeds == seeds;
  const bool patch = lining_patch(intruding, proud_median, seeds > 0 && lining_seeds == seeds, o.actuator, cfg);
  o.noise_only = patch && noise_only;
  if (patch) {
    // A patch of the lining itself (a change of cross-section) has no volume of its own: the PCA box,
    // as the reference system reports it, and that box's volume. The refined fit and the volume
    // estimate are for objects; at a change of cross-section, 150-300 patches a cycle, they were half
    // of the features' time.
    o.box = pca_box(xyz);
    o.volume_m3 = o.box.volume_m3();
  } else {
    const std::vector<Eigen::Vector3d> support = box_support(xyz);
    o.box = fit_box(xyz, support);
    shape = estimate_volume(xyz, support, on_lining ? normal : Eigen::Vector3d::Zero(), o.height_m);
    o.volume_m3 = shape.volume_m3;
  }

  const double along = s_hi - s_lo;
  const double across = o.box.extent_m[1];
  const double slope = slope_of(n, sum_s, sum_s2, sum_h, sum_sh);
  o.obstacle_class = classify(o, along, across, slope, patch, cfg);
  // A compact object stands on the lining beside the antennas; beside the arm's mast (actuator 0,
  // a metre and more from the lining) the "lining" of the filter's cells is whatever surface is
  // there, often the anchor's wires themselves, and moving a fragment of them "half its height off
  // that lining" put it 0.46 m below the wire it was on (a false alarm in the anchor scenario). The
  // same beside an antenna's faces that look away from the lining, where there is no lining model.
  const bool beside_lining = o.actuator != 0 && lining_modelled;
  if (o.obstacle_class == tg::obstacle::CLASS_RAISED_OBJECT && on_lining && beside_lining && n_yz.squaredNorm() > 0.5) {
    // Its across width: the box's extent across the track and the lining normal.
    const Eigen::Vector3d across_dir = normal.cross(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX()).normalized();
    across_of.clear();
    for (const auto& p : xyz) across_of.push_back(p.dot(across_dir));
    const CompactShape d = compact_shape(ahead_of, placed_proud, across_of, noise_m, cfg.front_quantile);
    o.volume_m3 = d.height_m * d.across_m * d.thickness_m * (d.round.value_or(shape.round) ? kPi / 4 : 1.0);
    // A thin object's nearest part is its top, which few beams meet (sampled_tip). Taken once its class
    // is final (extend_thin_tops): a fragment of a cable or a wire is a thin "raised object" here. The
    // k-th nearest point (the clearance's own rank) and the spread of the heights from the k-th highest
    // down: one stray point sets neither (a return 30 mm out of the lining beside two at its noise
    // became a notice 40 mm from an antenna). Of at least k + 3 points: with fewer the spread counts
    // twice or more, and a 3-point patch of the lining's noise 13 m ahead came inside the margin (a
    // warning for a lining that does not intrude). Not where that point already lies deeper inside the
    // plain envelope than the margin: alarmed whatever its tip, and there the "thin object" was the
    // converging wires near an anchor (3 points spread over 24 cm, a tip 20 cm nearer still). Nor
    // where most of its points stand out of the nominal lining, not of a model of it: far ahead at a
    // change of cross-section, the lining's own fragments stood 10 cm "proud" of the nominal gap, and
    // their tips set the change's clearance 1 cm too near in the median cycle (sections_load). Nor
    // where the lining itself lies inside the margin: there the "thin objects" were the edges and
    // ramps of a change standing out of the lining's model (sections_load: 449 a run, none an object);
    // an object standing on such a lining keeps its points' own clearance.
    const size_t k = robust_rank(section.size(), cfg.clearance_quantile, cfg.clearance_rank);
    if (d.across_m < kBlendWidth && section.size() >= k + 3 && 2 * lining_nominal < members.size()) {
      const auto& [kth_m, kth_yz] = section[k];
      lining_of.clear();
      for (uint32_t m : members) lining_of.push_back(ctx.candidates[m].lining_clearance_m);
      const double lining_m = median(lining_of);
      if (kth_m >= -ctx.envelope->margin_m() && lining_m >= ctx.envelope->margin_m()) {
        // The heights' spread from the k-th highest (the top, same rank as the clearance's) down.
        const double spread_m = top_m - *std::min_element(proud.begin(), proud.end());
        o.tip_clearance_m = sampled_tip(kth_m, spread_m, section.size(), k);
        Eigen::Vector2f tip_from = kth_yz;
        double tip_from_m = kth_m;
        if (with_evidence && placed_section.size() >= placed_k + 3) {
          const double top_w = high_quantile(placed_proud, cfg.clearance_quantile, cfg.clearance_rank);
          const double lowest_w = *std::min_element(placed_proud.begin(), placed_proud.end());
          const auto& [kth_w, kth_w_yz] = placed_section[placed_k];
          const double tip_w = sampled_tip(kth_w, top_w - lowest_w, placed_section.size(), placed_k);
          if (tip_w < o.tip_clearance_m) {
            o.tip_clearance_m = tip_w;
            tip_from = kth_w_yz;
            tip_from_m = kth_w;
          }
        }
        o.tip_normal_yz = n_yz.cast<float>();
        o.tip_yz_m = tip_from + static_cast<float>(tip_from_m - o.tip_clearance_m) * o.tip_normal_yz;
      }
    }
    // Ahead is along the direction of travel; the path's heading turns it on a curve.
    const Eigen::Vector3d forward = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(o.direction, 0, 0);
    o.centroid_m += d.along_m * forward + d.normal_m * normal;
    o.chainage_m += d.along_m * o.direction;
    o.lateral_m += d.normal_m * n_yz.x();
    o.vertical_m += d.normal_m * n_yz.y();
  }
  // The profile: the cross-section covered, nearest points first (they set the retraction; section is
  // sorted so), without those nearer than the robust clearance (noise, as for the clearance itself).
  size_t skip = 0;
  while (skip + 1 < section.size() && section[skip].first < o.clearance_m - 1e-6) ++skip;
  section_yz.clear();
  for (size_t k = skip; k < section.size(); ++k) section_yz.push_back(section[k].second);
  cover_section(section_yz, o.profile_yz_m);
  return o;
}

}  // namespace

std::vector<Obstacle> describe(const cluster::Clusters& clusters, const Context& ctx, const FeatureConfig& cfg, int threads) {
  std::vector<Obstacle> out(clusters.members.size());
  std::vector<Scratch> scratch(static_cast<size_t>(std::max(1, threads)));
  parallel_for(out.size(), threads, [&](size_t k, int worker) {
    out[k] = describe_one(clusters.members[k], ctx, cfg, scratch[static_cast<size_t>(worker)]);
  });
  return out;
}

void cover_section(std::span<const Eigen::Vector2f> yz_m, std::vector<Eigen::Vector2f>& profile) {
  std::unordered_set<int64_t> taken;
  taken.reserve(yz_m.size());
  for (const auto& p : yz_m)
    if (taken.insert(profile_cell(p)).second) profile.push_back(p);
}

namespace {

// The gap along the track between two obstacles' spans (0 when they overlap).
double gap_along_m(const Obstacle& a, const Obstacle& b) {
  return std::max({0.0, b.chainage_near_m - a.chainage_far_m, a.chainage_near_m - b.chainage_far_m});
}

// Groups (connected components) of the obstacles `member` accepts, joined pairwise where `linked`
// says: each obstacle's group (an index; its own for those not accepted).
template <class Member, class Linked>
std::vector<size_t> group_of(const std::vector<Obstacle>& obs, Member member, Linked linked) {
  const size_t n = obs.size();
  std::vector<size_t> parent(n);
  for (size_t k = 0; k < n; ++k) parent[k] = k;
  auto root = [&](size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (size_t a = 0; a < n; ++a) {
    if (!member(obs[a])) continue;
    for (size_t b = a + 1; b < n; ++b) {
      if (member(obs[b]) && obs[a].direction == obs[b].direction && linked(obs[a], obs[b])) parent[root(a)] = root(b);
    }
  }
  for (size_t k = 0; k < n; ++k) parent[k] = root(k);
  return parent;
}

// A catenary frame far ahead: a few fragments of its tubes and plates, each alone a "raised object",
// side by side at one chainage across the section. Fragments at least kFrameWide_m wide (not cables,
// not the lining, not bolts) whose spans along the track overlap (within kFrameGap_m) and that lie
// within kFrameLink_m of one another across the section join; a group spread over more than
// kFrameSpread_m of the section is a frame.
constexpr double kFrameGap_m = 0.15, kFrameLink_m = 1.2, kFrameSpread_m = 0.5, kFrameWide_m = 0.03;

void classify_frames(std::vector<Obstacle>& obs) {
  auto part = [](const Obstacle& o) {
    return (o.obstacle_class == tg::obstacle::CLASS_RAISED_OBJECT || o.obstacle_class == tg::obstacle::CLASS_CATENARY_FRAME) &&
           o.box.extent_m[1] >= kFrameWide_m;
  };
  // Side by side: their spans along the track meet, and they are near across the section.
  auto beside = [](const Obstacle& a, const Obstacle& b) {
    return gap_along_m(a, b) <= kFrameGap_m && std::hypot(a.lateral_m - b.lateral_m, a.vertical_m - b.vertical_m) <= kFrameLink_m;
  };
  const auto group = group_of(obs, part, beside);
  std::vector<Eigen::Vector4d> box(obs.size(), Eigen::Vector4d(INFINITY, INFINITY, -INFINITY, -INFINITY));  // y, z lo; y, z hi
  for (size_t k = 0; k < obs.size(); ++k) {
    if (!part(obs[k])) continue;
    auto& b = box[group[k]];
    b = Eigen::Vector4d(std::min(b[0], obs[k].lateral_m), std::min(b[1], obs[k].vertical_m), std::max(b[2], obs[k].lateral_m),
                        std::max(b[3], obs[k].vertical_m));
  }
  // An anchor section's wires near the anchor point diverge across the section, and their wide
  // fragments side by side look like a frame's: a group with a member beside an anchor section (a
  // rising chain, or a rising cluster of its own) is a part of it. On anchor_section.yaml 194 of the
  // anchor's 637 reports, holding most of its points, had been frames.
  std::vector<size_t> anchors;
  for (size_t k = 0; k < obs.size(); ++k)
    if (obs[k].obstacle_class == tg::obstacle::CLASS_ANCHOR_SECTION) anchors.push_back(k);
  auto beside_anchor = [&](const Obstacle& o) {
    for (size_t a : anchors) {
      if (obs[a].direction == o.direction && beside(o, obs[a])) return true;
    }
    return false;
  };
  std::vector<bool> anchor_group(obs.size(), false);
  for (size_t k = 0; k < obs.size(); ++k)
    if (part(obs[k]) && beside_anchor(obs[k])) anchor_group[group[k]] = true;
  for (size_t k = 0; k < obs.size(); ++k) {
    const auto& b = box[group[k]];
    if (!part(obs[k])) continue;
    if (anchor_group[group[k]]) {
      obs[k].obstacle_class = tg::obstacle::CLASS_ANCHOR_SECTION;
    } else if (std::hypot(b[2] - b[0], b[3] - b[1]) > kFrameSpread_m) {
      obs[k].obstacle_class = tg::obstacle::CLASS_CATENARY_FRAME;
    }
  }
  // Then the small fragments beside an anchor section (parts of it, as above) and beside a frame: a
  // "raised object" of any width whose span along the track meets a frame's (within kFrameGap_m) and
  // lies within kFrameLink_m of it across the section is a part of its tubes. Over generated runs,
  // 38 % of a frame's reports were such fragments called raised objects (a thin tube seen end-on far
  // ahead), and 2 % of the raised objects' reports lay that near a frame.
  std::vector<size_t> frames;
  for (size_t k = 0; k < obs.size(); ++k)
    if (obs[k].obstacle_class == tg::obstacle::CLASS_CATENARY_FRAME) frames.push_back(k);
  for (auto& o : obs) {
    if (o.obstacle_class != tg::obstacle::CLASS_RAISED_OBJECT) continue;
    if (beside_anchor(o)) {
      o.obstacle_class = tg::obstacle::CLASS_ANCHOR_SECTION;
      continue;
    }
    for (size_t f : frames) {
      const Obstacle& frame = obs[f];
      if (frame.direction == o.direction && beside(o, frame)) {
        o.obstacle_class = tg::obstacle::CLASS_CATENARY_FRAME;
        break;
      }
    }
  }
}

}  // namespace

void classify_chains(std::vector<Obstacle>& obs, const FeatureConfig& cfg) {
  if (obs.size() < 2) return;
  if (cfg.chain_gap_m > 0) {
    // Patches of only the lining's noise (noise_only) join chains too, as links between other
    // fragments, never between themselves, and only the other members' span makes a chain long enough
    // for a wire: a 50 mm cable fills the filter's cells along it, becomes their "lining", and its own
    // noise inside the margin is then "the lining's". Far ahead such patches bridge the gaps between
    // its other fragments; without them the cable fell apart into pieces too short to chain (its
    // share of reports with its class 91 -> 65 %). Linked among themselves, a transition's scatter of
    // hundreds of them joined a bolt on it to patches metres away: a "cable".
    auto thin = [&](const Obstacle& o) {
      return (o.obstacle_class != tg::obstacle::CLASS_CROSS_SECTION_CHANGE || o.noise_only) && o.box.extent_m[1] <= cfg.thin_m;
    };
    const auto group = group_of(obs, thin, [&](const Obstacle& a, const Obstacle& b) {
      if (a.noise_only && b.noise_only) return false;
      const double gap = gap_along_m(a, b);
      const double offset = std::hypot(a.lateral_m - b.lateral_m, a.vertical_m - b.vertical_m);
      return gap <= cfg.chain_gap_m &&
             offset <= cfg.chain_offset_m + cfg.chain_turn * std::max(gap, std::abs(a.chainage_m - b.chainage_m));
    });
    // Per chain: its span, and least-squares slopes along it. Beside the lining the fragments' height
    // above it tells a wire that leaves it; beside the mast the filter's "lining" is the wire itself,
    // and the chain's course across the section tells instead.
    struct Chain {
      int members = 0, beside_mast = 0;
      double lo = INFINITY, hi = -INFINITY;  // the span along the track of its members other than noise patches
      double s = 0, s2 = 0, h = 0, sh = 0, y = 0, sy = 0, z = 0, sz = 0;
    };
    std::vector<Chain> chain(obs.size());
    for (size_t k = 0; k < obs.size(); ++k) {
      if (!thin(obs[k])) continue;
      const Obstacle& o = obs[k];
      Chain& c = chain[group[k]];
      ++c.members;
      c.beside_mast += o.actuator == 0;
      if (!o.noise_only) {
        c.lo = std::min(c.lo, o.chainage_near_m);
        c.hi = std::max(c.hi, o.chainage_far_m);
      }
      c.s += o.chainage_m;
      c.s2 += o.chainage_m * o.chainage_m;
      c.h += o.height_m;
      c.sh += o.chainage_m * o.height_m;
      c.y += o.lateral_m;
      c.sy += o.chainage_m * o.lateral_m;
      c.z += o.vertical_m;
      c.sz += o.chainage_m * o.vertical_m;
    }
    for (size_t k = 0; k < obs.size(); ++k) {
      const Chain& c = chain[group[k]];
      if (!thin(obs[k]) || c.members < 2 || c.hi - c.lo < cfg.long_m) continue;
      const double m = c.members;
      const double slope = 2 * c.beside_mast > c.members
                               ? std::hypot(slope_of(m, c.s, c.s2, c.y, c.sy), slope_of(m, c.s, c.s2, c.z, c.sz))
                               : slope_of(m, c.s, c.s2, c.h, c.sh);
      obs[k].obstacle_class = std::abs(slope) > cfg.slope ? tg::obstacle::CLASS_ANCHOR_SECTION : tg::obstacle::CLASS_CABLE;
    }
  }
  classify_frames(obs);
}

void include_corridor_parts(std::vector<Obstacle>& obstacles, const std::vector<Obstacle>& blockers, double reach_m) {
  for (auto& o : obstacles) {
    for (const auto& b : blockers) {
      if (b.direction != o.direction || b.chainage_near_m > o.chainage_far_m + reach_m || b.chainage_far_m < o.chainage_near_m - reach_m) {
        continue;
      }
      o.clearance_now_m = std::min(o.clearance_now_m, b.clearance_now_m);
    }
  }
}

namespace {

// Part s joins obstacle p (absorb_blend_shadows, absorb_strays): its points, profile and span; p
// keeps its own position, size, class and clearance at the working position (the nearer).
void absorb(Obstacle& p, const Obstacle& s) {
  p.clearance_now_m = std::min(p.clearance_now_m, s.clearance_now_m);
  p.profile_yz_m.insert(p.profile_yz_m.end(), s.profile_yz_m.begin(), s.profile_yz_m.end());
  p.points += s.points;
  p.min_m = p.min_m.cwiseMin(s.min_m);
  p.max_m = p.max_m.cwiseMax(s.max_m);
  p.chainage_near_m = std::min(p.chainage_near_m, s.chainage_near_m);
  p.chainage_far_m = std::max(p.chainage_far_m, s.chainage_far_m);
  p.distance_ahead_m = std::min(p.distance_ahead_m, s.distance_ahead_m);
}

// Removes the absorbed, order kept.
void remove_gone(std::vector<Obstacle>& obs, const std::vector<bool>& gone) {
  size_t w = 0;
  for (size_t k = 0; k < obs.size(); ++k) {
    if (gone[k]) continue;
    // Not onto itself: a vector moved onto itself is left empty (every profile was lost that way once,
    // and the decision planned without them).
    if (w != k) obs[w] = std::move(obs[k]);
    ++w;
  }
  obs.resize(w);
}

// Obstacles in order of size, largest first, so that a part joins the largest that can take it.
std::vector<size_t> by_size(const std::vector<Obstacle>& obs) {
  std::vector<size_t> order(obs.size());
  for (size_t k = 0; k < obs.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return obs[a].points > obs[b].points; });
  return order;
}

}  // namespace

void absorb_strays(std::vector<Obstacle>& obs, int stray_points, double reach_m) {
  constexpr double kSpanSlack_m = 0.05;  // a stray within the obstacle's span, give or take
  if (reach_m <= 0 || stray_points <= 0 || obs.size() < 2) return;
  std::vector<bool> gone(obs.size(), false);
  const double reach2 = reach_m * reach_m;
  for (size_t pi : by_size(obs)) {
    if (gone[pi]) continue;
    Obstacle& p = obs[pi];
    const int8_t c = p.obstacle_class;
    if (c != tg::obstacle::CLASS_CABLE && c != tg::obstacle::CLASS_ANCHOR_SECTION && c != tg::obstacle::CLASS_CATENARY_FRAME) continue;
    if (p.points <= stray_points) continue;
    // Near its own profile, not the strays' it has taken: they do not reach further.
    const size_t own = p.profile_yz_m.size();
    for (size_t si = 0; si < obs.size(); ++si) {
      if (si == pi || gone[si]) continue;
      const Obstacle& s = obs[si];
      if (s.points > stray_points || s.direction != p.direction || s.actuator != p.actuator || s.clearance_m < p.clearance_m) continue;
      if (s.chainage_near_m < p.chainage_near_m - kSpanSlack_m || s.chainage_far_m > p.chainage_far_m + kSpanSlack_m) continue;
      bool near = false;
      for (size_t j = 0; j < s.profile_yz_m.size() && !near; ++j) {
        for (size_t k = 0; k < own && !near; ++k) near = (s.profile_yz_m[j] - p.profile_yz_m[k]).cast<double>().squaredNorm() <= reach2;
      }
      if (!near) continue;
      absorb(p, s);
      gone[si] = true;
    }
  }
  remove_gone(obs, gone);
}

void extend_thin_tops(std::vector<Obstacle>& obs) {
  for (auto& o : obs) {
    if (o.obstacle_class != tg::obstacle::CLASS_RAISED_OBJECT || !(o.tip_clearance_m < o.clearance_m)) continue;
    const double deeper_m = o.clearance_m - o.tip_clearance_m;
    o.clearance_m = o.tip_clearance_m;
    o.clearance_now_m -= deeper_m;
    // Its height stays as measured, what the decision's notice compares (notice_min_height_m): moved,
    // a 4-point patch of the lining between two antennas, 28 cm from both, crossed it by 4 mm and was
    // a false detection (thin_bolts_study with approach evidence). Its volume's centre is half its
    // estimated height out of the lining (describe.cpp, compact_shape). The normal is the
    // cross-section's: the path's heading turns it by less than a hundredth of a radian 20 m ahead on
    // a 5000 m curve, a hundredth of a millimetre here.
    const Eigen::Vector2d half_m = 0.5 * deeper_m * o.tip_normal_yz.cast<double>();
    o.centroid_m += Eigen::Vector3d(0, half_m.x(), half_m.y());
    o.lateral_m += half_m.x();
    o.vertical_m += half_m.y();
    o.profile_yz_m.push_back(o.tip_yz_m);
    std::rotate(o.profile_yz_m.begin(), o.profile_yz_m.end() - 1, o.profile_yz_m.end());  // first: nearest
  }
}

void absorb_blend_shadows(std::vector<Obstacle>& obs, double reach_m) {
  constexpr double kShadowOverlap_m = 0.02;  // a shadow begins where its object ends, give or take
  if (reach_m <= 0 || obs.size() < 2) return;
  std::vector<bool> gone(obs.size(), false);
  for (size_t pi : by_size(obs)) {
    if (gone[pi]) continue;
    Obstacle& p = obs[pi];
    // Only behind compact objects: a frame's or the lining's small neighbours are as likely parts of
    // them.
    if (p.obstacle_class != tg::obstacle::CLASS_RAISED_OBJECT) continue;
    const double dir = p.direction;
    const double p_far = dir * (dir > 0 ? p.chainage_far_m : p.chainage_near_m);
    for (size_t si = 0; si < obs.size(); ++si) {
      if (si == pi || gone[si]) continue;
      const Obstacle& s = obs[si];
      // Nearer the lining than the object, so no nearer the envelope either: absorbing it never
      // lowers the object's clearance.
      if (s.direction != p.direction || s.actuator != p.actuator || s.points > p.points ||
          s.obstacle_class != tg::obstacle::CLASS_RAISED_OBJECT || s.clearance_m < p.clearance_m) {
        continue;
      }
      const double s_near = dir * (dir > 0 ? s.chainage_near_m : s.chainage_far_m);
      if (s_near < p_far - kShadowOverlap_m || s_near - p_far > reach_m) continue;
      if (s.height_m > p.height_m + 0.01) continue;
      if (std::hypot(s.lateral_m - p.lateral_m, s.vertical_m - p.vertical_m) > p.height_m + 0.05) continue;
      absorb(p, s);
      gone[si] = true;
    }
  }
  remove_gone(obs, gone);
}

void merge_lining_patches(std::vector<Obstacle>& obs, const FeatureConfig& cfg) {
  const double gap_m = cfg.patch_gap_m;
  if (gap_m <= 0 || obs.size() < 2) return;
  auto patch = [](const Obstacle& o) { return o.obstacle_class == tg::obstacle::CLASS_CROSS_SECTION_CHANGE; };
  const auto group = group_of(obs, patch, [&](const Obstacle& a, const Obstacle& b) {
    return a.actuator == b.actuator && gap_along_m(a, b) <= gap_m;
  });
  // Each change's patches, nearest the envelope first (then nearest ahead): the first takes the others.
  std::vector<size_t> order;
  for (size_t k = 0; k < obs.size(); ++k)
    if (patch(obs[k])) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (obs[a].clearance_m != obs[b].clearance_m) return obs[a].clearance_m < obs[b].clearance_m;
    return obs[a].distance_ahead_m < obs[b].distance_ahead_m;
  });
  constexpr size_t kNone = std::numeric_limits<size_t>::max();
  std::vector<size_t> taker(obs.size(), kNone);
  std::vector<bool> gone(obs.size(), false);
  // Per change (by its taker): the patches' clearances at the working position and at the arm's pose.
  std::vector<std::vector<double>> clearance(obs.size()), clearance_now(obs.size());
  for (size_t k : order) {
    size_t& t = taker[group[k]];
    if (t == kNone) t = k;
    clearance[t].push_back(obs[k].clearance_m);
    clearance_now[t].push_back(obs[k].clearance_now_m);
    if (t == k) continue;
    absorb(obs[t], obs[k]);
    gone[k] = true;
  }
  std::vector<Eigen::Vector2f> profile;
  for (size_t k = 0; k < obs.size(); ++k) {
    if (clearance[k].size() < 2) continue;
    // One surface seen in many small patches, each clearance a low quantile of a few points: the
    // least of hundreds of them is the noise's extreme (26 mm nearer than the lining in the unit test).
    // The same low quantile over the patches, without a rank: of a few patches, the nearest.
    obs[k].clearance_m = low_quantile(clearance[k], cfg.clearance_quantile, 0);
    obs[k].clearance_now_m = low_quantile(clearance_now[k], cfg.clearance_quantile, 0);
    profile.clear();
    cover_section(obs[k].profile_yz_m, profile);
    obs[k].profile_yz_m.swap(profile);
  }
  remove_gone(obs, gone);
}

}  // namespace tg::features
