# Not in ctest (178 s in process). 400 m with 5 anchor sections per km, 60 raised objects and 10
# cables per km, 8 km/h on a 5500 m left-hand curve (seed 101).
#   build/dev/bin/tg-risk-study --scenario tests/scenario/anchors_dense.yaml
# Every anchor, frame and change is warned 3-20 m ahead; each anchor alarms at -100 to -132 mm (no
# retraction of this arm clears an anchor: the train must stop, as in anchor_section.yaml).
# Found here (2026-12-20) and fixed the same day: one false alarm (2.5 per km). About 3 m ahead,
# beside the second anchor's wires, a 3-point "raised object" 0.32 m from the wires (beyond the
# scorer's 0.30 m match radius), at -117 mm, for two cycles while that anchor itself alarmed. Its
# points lay radially between the wires and the lining, in line with head F2 (42 deg up), whose beams
# there meet the wires and the lining behind them less than the 0.5 m return separation apart:
# returns blending the two (mixed pixels). The same happened beside one of three anchors of seed 131
# (R 5500 m right). The wires there lie off antenna 1's inner face, where they had been their own
# "lining" (classed as the lining itself); that face now has no lining model
# (host/cluster/README.md), and a stray of a few points beside a wire or a frame within its span
# joins it (features::absorb_strays): 0 false alarms here and on seed 131, class 54 -> 68 %
# (73 % once an anchor's wires side by side are an anchor section rather than a frame).
# A run of this tunnel from chainage 128 did not show the blends: they depend on the exact frames.
name: anchors_dense
tunnel: {section: double_track_default, length_m: 420, alignment: {radius_m: 5500, turn: left}}
motion: {start_chainage_m: 0, speed_kmh: 8, time_scale: 1}
odometry: {scale_error: 0.004, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 101, from_m: 25, to_m: 400, anchor_sections_per_km: 5, raised_objects_per_km: 60, cables_per_km: 10}
