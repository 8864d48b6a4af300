# Not in ctest; the case for heads F1 and R1 tilted 17 deg up (tests/scenario/HISTORY.md, "no collision").
# A straight 320 m with more raised objects and cables than the default generator, at 10 km/h, seen by
# heads F1, F2 and R1:
#   build/<preset>/bin/tg-risk-study --scenario tests/scenario/frame_seen_late.yaml --heads F1,F2,R1
# The catenary frame near 124.5 m hangs its drop tube and brace into antenna 2's retraction corridor;
# with F1 tilted 20 deg up their lower part entered its view only 10-16 m ahead, too late for the pose
# that clears it (-67 mm); tilted 17 deg it is seen from 20 m (58 mm).
name: frame_seen_late
tunnel: {section: double_track_default, length_m: 320}
motion:
  start_chainage_m: 0
  time_scale: 1
  profile:
    - {to_kmh: 10, accel_m_s2: 0.3}
odometry: {scale_error: 0.005, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 21, from_m: 25, to_m: 300, raised_objects_per_km: 60, cables_per_km: 12}
