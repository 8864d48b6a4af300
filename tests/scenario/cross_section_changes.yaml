# Variable cross-section: a transition where the lining stands 50 mm in over the antennas' arc
# (2 m ramps: inside the 100 mm working gap, to be watched, not avoided), a niche in the left wall
# (never in the way), and a narrower section 120 mm in under antenna 2 (1 m ramps): 20 mm into the
# antenna's plain contour, 50 mm into the inflated envelope, so it must be warned.
name: cross_section_changes
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 10, time_scale: 1}
obstacles:
  - {id: 1, type: cross_section_change, transition: {from_chainage_m: 30, ramp_m: 2, length_m: 6, depth_m: 0.05, from_angle_deg: 40, to_angle_deg: 100}}
  - {id: 2, type: cross_section_change, niche: {chainage_m: 45, side: left}}
  - {id: 3, type: cross_section_change, transition: {from_chainage_m: 52, ramp_m: 1, length_m: 3, depth_m: 0.12, from_angle_deg: 60, to_angle_deg: 80}}
