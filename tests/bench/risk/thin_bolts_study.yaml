# Issue 5 item 8 study (not a ctest scenario; tests/bench/risk/evidence_study.sh runs it): 5, 10 and
# 20 mm bolts 100 mm proud (touching the antennas' plain contour at the working position, 30 mm into
# the safety margin) over the three antennas, 4 m apart, at 5 km/h: the first-warning distance
# distribution with the fixed 10-frame window and with approach-long evidence.
name: thin_bolts_study
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 5, time_scale: 1}
obstacles:
  - {id: 1, type: raised_object, bolt: {chainage_m: 32, angle_deg: 49, diameter_m: 0.005, height_m: 0.10}}
  - {id: 2, type: raised_object, bolt: {chainage_m: 36, angle_deg: 49, diameter_m: 0.01, height_m: 0.10}}
  - {id: 3, type: raised_object, bolt: {chainage_m: 40, angle_deg: 49, diameter_m: 0.02, height_m: 0.10}}
  - {id: 4, type: raised_object, bolt: {chainage_m: 44, angle_deg: 64, diameter_m: 0.005, height_m: 0.10}}
  - {id: 5, type: raised_object, bolt: {chainage_m: 48, angle_deg: 64, diameter_m: 0.01, height_m: 0.10}}
  - {id: 6, type: raised_object, bolt: {chainage_m: 52, angle_deg: 64, diameter_m: 0.02, height_m: 0.10}}
  - {id: 7, type: raised_object, bolt: {chainage_m: 56, angle_deg: 67, diameter_m: 0.005, height_m: 0.10}}
  - {id: 8, type: raised_object, bolt: {chainage_m: 60, angle_deg: 67, diameter_m: 0.01, height_m: 0.10}}
  - {id: 9, type: raised_object, bolt: {chainage_m: 64, angle_deg: 67, diameter_m: 0.02, height_m: 0.10}}
  - {id: 10, type: raised_object, bolt: {chainage_m: 68, angle_deg: 70, diameter_m: 0.005, height_m: 0.10}}
  - {id: 11, type: raised_object, bolt: {chainage_m: 72, angle_deg: 70, diameter_m: 0.01, height_m: 0.10}}
  - {id: 12, type: raised_object, bolt: {chainage_m: 76, angle_deg: 70, diameter_m: 0.02, height_m: 0.10}}
  - {id: 13, type: raised_object, bolt: {chainage_m: 80, angle_deg: 85, diameter_m: 0.005, height_m: 0.10}}
  - {id: 14, type: raised_object, bolt: {chainage_m: 84, angle_deg: 85, diameter_m: 0.01, height_m: 0.10}}
  - {id: 15, type: raised_object, bolt: {chainage_m: 88, angle_deg: 85, diameter_m: 0.02, height_m: 0.10}}
  - {id: 16, type: raised_object, bolt: {chainage_m: 92, angle_deg: 49, diameter_m: 0.005, height_m: 0.10}}
  - {id: 17, type: raised_object, bolt: {chainage_m: 96, angle_deg: 49, diameter_m: 0.01, height_m: 0.10}}
  - {id: 18, type: raised_object, bolt: {chainage_m: 100, angle_deg: 49, diameter_m: 0.02, height_m: 0.10}}
  - {id: 19, type: raised_object, bolt: {chainage_m: 104, angle_deg: 64, diameter_m: 0.005, height_m: 0.10}}
  - {id: 20, type: raised_object, bolt: {chainage_m: 108, angle_deg: 64, diameter_m: 0.01, height_m: 0.10}}
  - {id: 21, type: raised_object, bolt: {chainage_m: 112, angle_deg: 64, diameter_m: 0.02, height_m: 0.10}}
  - {id: 22, type: raised_object, bolt: {chainage_m: 116, angle_deg: 67, diameter_m: 0.005, height_m: 0.10}}
  - {id: 23, type: raised_object, bolt: {chainage_m: 120, angle_deg: 67, diameter_m: 0.01, height_m: 0.10}}
  - {id: 24, type: raised_object, bolt: {chainage_m: 124, angle_deg: 67, diameter_m: 0.02, height_m: 0.10}}
  - {id: 25, type: raised_object, bolt: {chainage_m: 128, angle_deg: 70, diameter_m: 0.005, height_m: 0.10}}
  - {id: 26, type: raised_object, bolt: {chainage_m: 132, angle_deg: 70, diameter_m: 0.01, height_m: 0.10}}
  - {id: 27, type: raised_object, bolt: {chainage_m: 136, angle_deg: 70, diameter_m: 0.02, height_m: 0.10}}
  - {id: 28, type: raised_object, bolt: {chainage_m: 140, angle_deg: 85, diameter_m: 0.005, height_m: 0.10}}
  - {id: 29, type: raised_object, bolt: {chainage_m: 144, angle_deg: 85, diameter_m: 0.01, height_m: 0.10}}
  - {id: 30, type: raised_object, bolt: {chainage_m: 148, angle_deg: 85, diameter_m: 0.02, height_m: 0.10}}
