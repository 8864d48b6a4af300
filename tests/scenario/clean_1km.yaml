# Issue 5's "zero false alarms on a clean 1 km tunnel": 1 km of a rough lining (4 mm rms relief,
# 15 mm deep construction joints every 12 m) on a 7000 m left-hand curve, nothing else, at the
# inspection speed, with odometry errors. Every warning here is a false alarm. Not in ctest through
# the real processes (12 minutes at time scale 1); in process (about 4 minutes):
#   build/dev/bin/tg-risk-study --scenario tests/scenario/clean_1km.yaml --heads F1,R1
name: clean_1km
tunnel: {section: double_track_default, length_m: 1030, alignment: {radius_m: 7000, turn: left}, lining: {roughness_mm: 4, joint_depth_mm: 15, seed: 3}}
motion: {start_chainage_m: 0, speed_kmh: 5, time_scale: 1}
odometry: {scale_error: 0.005, pulses_per_m: 200, slip_fraction: 0.02}
