# Demo world: a straight double-track tunnel with a few obstacles ahead of the inspection train.
# Chainage in metres along the track; on_lining places a box on the arch at angle_deg about the arch
# centre (0 = left springing, 90 = crown over the tunnel centre; the crown over our track is ~67 deg).
name: demo
tunnel:
  section: double_track_default
  length_m: 400
motion:
  start_chainage_m: 0
  speed_kmh: 10
  direction: forward
obstacles:
  - id: 1
    type: raised_object        # a bracket in antenna 2's path: 140 mm proud of the lining
    size_m: [0.10, 0.15, 0.14]
    on_lining: {chainage_m: 35.0, angle_deg: 67.0}
  - id: 2
    type: cable                # a cable lying on the lining, 25 mm: inside the 100 mm gap, no action
    shape: cylinder
    from_m: [50.0, -1.20, 8.255]
    to_m: [58.0, -1.20, 8.255]
    diameter_m: 0.025
  - id: 3
    type: catenary_frame       # a cantilever bracket near antenna 3: 250 mm proud of the lining
    size_m: [0.20, 0.30, 0.25]
    on_lining: {chainage_m: 62.0, angle_deg: 84.9}
