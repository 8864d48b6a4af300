// The spatial filter: which points of the watched zone are obstacle candidates. Two rules:
//  - inside the inflated envelope (clearance < margin): always a candidate, whatever it is (the lining
//    itself standing inwards at a change of cross-section is exactly such a case); marked when the
//    lining there lies beyond the margin and the point stands out of it less than a band seed must
//    (the near tail of the lining's noise: features take the lining's clearance for it);
//  - in the monitoring band (margin <= clearance < band): a candidate only when it stands proud of the
//    lining there;
//  - near a monitor contour (the lining between antennas, part of the detection width): a candidate
//    only when it stands proud of the lining. The GPR runs about 10 cm from the lining, so the lining sits just beyond the band and
//    its range noise reaches into it; comparing a point with a fixed distance would either miss what
//    stands 60 mm out of the lining or raise alarms on noise.
// The lining is modelled locally, per cell of (direction, actuator, s along the track, u along the
// contour's offset curve): the median of the points' clearances in each cell, their MAD as its spread,
// and, for each cell, a plane through the medians of its 3 x 3 neighbourhood (the lining's distance to
// the contour changes quickly near the contour's corners), refitted without the cells that stand out of
// it, so that an object filling a cell (a bracket) or a row of cells (a cable) does not become lining.
// A point is proud when it is nearer the envelope than the lining by max(k sigma, min_proud_m).
// Only the faces of an actuator that look at the lining (within 100 degrees of the way opposite its
// retraction: its outer and end faces, and the corners beside them) have a lining model: beside an
// inner face whatever is there is not the lining (anchor wires off an antenna's inner face were
// their own "lining"), and the lining is taken to lie beyond the window (lining_window_m), so
// everything in the band there is proud.
// Pure.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "host/envelope/sweep.hpp"

namespace tg::config {
class Node;
}

namespace tg::cluster {

struct FilterConfig {
  double lining_window_m = 0.15;     // points this near the plain envelope feed the lining model
  double cell_along_m = 0.5;         // lining cell along the track
  double cell_across_m = 0.10;       // lining cell along the contour
  double nominal_gap_m = 0.10;       // the GPR's working distance: the lining assumed where too few points tell
  double fallback_sigma_m = 0.015;   // lining spread assumed there
  // A cell whose lining spreads more than this is not one plain surface (beyond an antenna's end the
  // lining turns away within a cell: 22-32 mm there, 9-13 mm on the plain lining beside it); its
  // model is no better than its points' own distances (Candidate::lining_surface).
  double surface_sigma_m = 0.02;
  int min_cell_points = 6;           // fewer: the cell says nothing about the lining
  double proud_sigmas = 3.5;         // how far (in lining spreads) a point must stand out of the lining
  double min_proud_m = 0.02;         // ... and at least this far
  // Support: points that stand out of the lining less clearly join a cluster that candidates seed
  // (hysteresis, as edge detectors do): an object's lower part, which tells its size and position.
  double grow_sigmas = 2.75;
  double min_grow_m = 0.012;
};

FilterConfig parse_filter_config(config::Node& node);

struct Candidate {
  uint32_t zone_index;       // into the zone points
  bool seed;                 // a candidate proper; false: support (joins a cluster, cannot start one)
  bool intrusion;            // inside the inflated envelope
  bool lining_noise;         // ... only by the lining's noise: where the lining lies beyond the margin, out of it by less than a band seed
  bool lining_absent;        // beside a face looking away from the lining: no lining model; proud_m is
                             // then from the lining window (at least that far out of the lining)
  int8_t actuator;           // nearest actuator (exact)
  float clearance_m;         // exact signed distance to the plain working-position envelope (actuators)
  float lining_clearance_m;  // the lining's distance to the watched contour at this point (model)
  float proud_m;             // how far it stands out of the lining
  float lining_sigma_m;      // spread of the lining's points there (range noise along its normal)
  // Inside the inflated envelope and out of the modelled lining by less than a band seed, where the
  // model is one plain surface (its own cell spreads within surface_sigma_m, or follows its own plane
  // within it where the lining turns, or holds too few points among plain neighbours), wherever the
  // lining lies: the lining itself reaching in, whose distance here is surface_clearance_m, not this
  // return's noisy one.
  bool lining_surface = false;
  float surface_clearance_m = 0;  // the lining's model here, never beyond its own cell's median or plane (lining_surface)
  // Inside the inflated envelope and out of a lining that itself lies inside it by less than a band
  // seed: the lining reaching in, plain or not. The clustering links such points only among themselves
  // (pipeline::detect_obstacles), so an object standing on that lining is a cluster of its own.
  bool lining_inside = false;
  // The lining here is the nominal gap (FilterConfig::nominal_gap_m: too few points near it to model
  // it, as far ahead where the lining steps into the envelope), not a model of it.
  bool lining_nominal = false;
  // Approach-long evidence (densify::kEvidenceSlot), standing out of the lining as a seed would: never
  // a seed, and never a link between the window's own candidates (pipeline::detect_obstacles).
  bool evidence = false;
};

struct FilterResult {
  std::vector<Candidate> candidates;  // in zone order: seeds and support
  int64_t support_points = 0;
  int64_t intrusion_points = 0;
  int64_t proud_points = 0;
  int64_t band_points = 0;            // in the band (margin .. band), proud or not (by the grid clearance when not proud)
  int64_t lining_cells = 0;           // cells with enough points to model the lining
  int64_t fallback_points = 0;        // band points judged against the nominal lining
  int64_t refined_points = 0;         // grid clearances replaced by exact ones (the points that may be candidates)
};

// zone: the sweep's points (watch distance >= band). band_m: the monitoring band (plain envelope).
FilterResult spatial_filter(std::span<const envelope::ZonePoint> zone, const envelope::SweptEnvelope& envelope,
                            double band_m, const FilterConfig& config);

}  // namespace tg::cluster
