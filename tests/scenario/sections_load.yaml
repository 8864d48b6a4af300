# A load case, not in ctest: a tunnel of frequent, deep changes of cross-section (transitions 5-20 cm
# into the envelope, niches), 5 km/h on a 7000 m right-hand curve. The lining stepping in across the
# zone gives 60,000-76,000 candidates and 150-300 patches a cycle: what bounds the host's cycle time.
#   build/dev/bin/tg-risk-study --scenario tests/scenario/sections_load.yaml --duration-s 30
#   tests/support/in_netns.sh build/dev/tests/bin/tg-run-scenario --scenario tests/scenario/sections_load.yaml --duration-s 32
name: sections_load
tunnel: {section: double_track_default, length_m: 300, alignment: {radius_m: 7000, turn: right}}
motion: {start_chainage_m: 20, speed_kmh: 5, time_scale: 1}
odometry: {scale_error: 0.002, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 73, from_m: 25, to_m: 270, transitions_per_km: 12, transition_depth_m: [0.05, 0.2], niches_per_km: 12, raised_objects_per_km: 0, cables_per_km: 0, anchor_sections_per_km: 0, catenary_spacing_m: 0}
