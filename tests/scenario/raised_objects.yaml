# Raised objects (bolts, screws, brackets 5-30 mm wide, 60-200 mm proud) across the antennas'
# detection width (about 45-90 deg about the arch centre), 22 m and more ahead of the arm at start.
# The train runs at 10 km/h, in real time (time_scale 1: see README.md, "Time scale").
name: raised_objects
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 10, time_scale: 1}
obstacles:
  - {id: 1, type: raised_object, bolt: {chainage_m: 31, angle_deg: 67, diameter_m: 0.005, height_m: 0.06}}
  - {id: 2, type: raised_object, bolt: {chainage_m: 34, angle_deg: 50, diameter_m: 0.010, height_m: 0.10}}
  - {id: 3, type: raised_object, size_m: [0.02, 0.03, 0.15], on_lining: {chainage_m: 37, angle_deg: 85}}
  - {id: 4, type: raised_object, bolt: {chainage_m: 40, angle_deg: 75, diameter_m: 0.008, height_m: 0.08}}
  - {id: 5, type: raised_object, size_m: [0.03, 0.02, 0.06], on_lining: {chainage_m: 43, angle_deg: 57}}
  - {id: 6, type: raised_object, size_m: [0.10, 0.15, 0.14], on_lining: {chainage_m: 46, angle_deg: 67}}
