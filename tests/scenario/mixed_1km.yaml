# A mixed 1 km run: every obstacle class from the seeded generator on a 6000 m left-hand curve, the
# train accelerating to 10 km/h and inspecting. Not part of ctest (6 minutes at time scale 1): run it
# with tests/scenario/run_mixed_1km.sh. mixed_short.yaml is the same tunnel's first 150 m.
name: mixed_1km
tunnel: {section: double_track_default, length_m: 1100, alignment: {radius_m: 6000, turn: left}}
motion:
  start_chainage_m: 0
  time_scale: 1
  profile:
    - {to_kmh: 10, accel_m_s2: 0.3}
odometry: {scale_error: 0.005, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 11, from_m: 25, to_m: 1080}
