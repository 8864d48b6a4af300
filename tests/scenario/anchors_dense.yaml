# Not in ctest: an open finding (2026-12-20). 400 m with 5 anchor sections per km, 60 raised objects
# and 10 cables per km, 8 km/h on a 5500 m left-hand curve (seed 101).
#   build/dev/bin/tg-risk-study --scenario tests/scenario/anchors_dense.yaml
# Every anchor, frame and change is warned 3-20 m ahead; each anchor alarms at -100 to -132 mm (no
# retraction of this arm clears an anchor: the train must stop, as in anchor_section.yaml). One false
# alarm (2.5 per km): about 3 m ahead, beside the second anchor's wires, a 3-point "raised object" 5-12
# cm proud of the lining, 0.32 m from the wires (beyond the scorer's 0.30 m match radius), at -117 mm,
# for two cycles while that anchor itself alarmed. Its points lie radially between the wires and the
# lining, in line with head F2 (42 deg up), whose beams there meet the wires and the lining behind
# them less than the 0.5 m return separation apart: returns blending the two (mixed pixels). The same
# happened beside one of three anchors of seed 131 (R 5500 m right). A cluster between a wire and the
# lining along a head's beam could be absorbed by the wire as blend shadows behind bolts are
# (features::absorb_blend_shadows), but the wires there are classed as lining patches (their height
# above the lining model is under 15 mm), so that test has nothing to go by yet.
name: anchors_dense
tunnel: {section: double_track_default, length_m: 420, alignment: {radius_m: 5500, turn: left}}
motion: {start_chainage_m: 0, speed_kmh: 8, time_scale: 1}
odometry: {scale_error: 0.004, pulses_per_m: 200, slip_fraction: 0.02}
generator: {seed: 101, from_m: 25, to_m: 400, anchor_sections_per_km: 5, raised_objects_per_km: 60, cables_per_km: 10}
