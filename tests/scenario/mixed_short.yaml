# The first 200 m of mixed_1km.yaml (same seed, curve and profile, so the same obstacles): the bounded
# variant that ctest runs over its first 150 m.
name: mixed_short
tunnel: {section: double_track_default, length_m: 220, alignment: {radius_m: 6000, turn: left}}
motion:
  start_chainage_m: 0
  time_scale: 1
  profile:
    - {to_kmh: 10, accel_m_s2: 0.3}
odometry: {scale_error: 0.005, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 11, from_m: 25, to_m: 200}
