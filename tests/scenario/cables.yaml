# Special cables along the lining, 5-50 mm across, sagging between clips, under the antennas.
name: cables
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 10, time_scale: 1}
obstacles:
  - {id: 1, type: cable, diameter_m: 0.005, along_lining: {from_chainage_m: 31, to_chainage_m: 37, angle_deg: 67, sag_m: 0.005}}
  - {id: 2, type: cable, diameter_m: 0.025, along_lining: {from_chainage_m: 40, to_chainage_m: 50, angle_deg: 52, sag_m: 0.02}}
  - {id: 3, type: cable, diameter_m: 0.050, along_lining: {from_chainage_m: 53, to_chainage_m: 61, angle_deg: 83, to_angle_deg: 80, standoff_m: 0.03, sag_m: 0.03}}
