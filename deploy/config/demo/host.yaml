# tg-host for the demo: three heads, the simulated arm controller on loopback port 1502.
heads:
  - {id: F1, end: A}
  - {id: F2, end: A}
  - {id: R1, end: B}
roi:
  max_range_m: 40
  keep_box: {min_m: [-30, -8, -1], max_m: [30, 8, 10]}
  exclude_boxes:
    - {name: car_body, min_m: [-13, -1.7, -0.3], max_m: [13, 1.7, 4.45]}
    - {name: arm, min_m: [-1.0, -3.0, 4.45], max_m: [1.0, 3.0, 8.6]}
envelope:
  margin_m: 0.03
  monitor_band_m: 0.08         # lining is 0.10 from the antennas; its noise in the band is told apart by the lining model
  zone_ahead_m: [3, 20]
  arm_x_extent_m: [-0.75, 0.75]
  actuators:
    - name: arm                # the mast from the car roof to the antenna frame, beside the catenary
      retract_direction: [-0.3906, -0.9205]
      contour_m: [1.0, 4.45, 1.3, 4.45, 1.3, 6.2, 1.0, 6.2]
    # Each antenna: outer face follows the arch 100 mm from the lining (the GPR's working distance),
    # 250 mm deep, 1 m along the arch; antennas 2 m apart span the 5 m detection width.
    - name: antenna_1
      retract_direction: [-0.6547, -0.7559]
      contour_m: [1.989, 6.42, 1.81, 6.595, 1.624, 6.762, 1.432, 6.922, 1.234, 7.074, 1.086, 6.873, 1.811, 6.245]
    - name: antenna_2
      retract_direction: [-0.3906, -0.9205]
      contour_m: [0.413, 7.586, 0.189, 7.697, -0.039, 7.799, -0.271, 7.893, -0.507, 7.976, -0.586, 7.739, 0.297, 7.364]
    - name: antenna_3
      retract_direction: [-0.0888, -0.9961]
      contour_m: [-1.445, 8.211, -1.692, 8.248, -1.941, 8.275, -2.19, 8.292, -2.44, 8.3, -2.442, 8.05, -1.487, 7.965]
  # The lining between the antennas is part of the 5 m detection width: watched, never acted on.
  # Strips 100-250 mm from the lining over the gaps (53.7-62.5 and 71.6-80.4 deg about the arch centre).
  monitor_contours:
    - name: gap_1_2
      contour_m: [1.234, 7.074, 1.036, 7.214, 0.833, 7.346, 0.626, 7.470, 0.413, 7.586, 0.344, 7.453, 0.551, 7.340, 0.754, 7.219, 0.952, 7.090, 1.145, 6.953]
    - name: gap_2_3
      contour_m: [-0.507, 7.976, -0.738, 8.049, -0.971, 8.112, -1.207, 8.166, -1.445, 8.211, -1.470, 8.063, -1.238, 8.019, -1.008, 7.966, -0.780, 7.905, -0.554, 7.834]
decision:
  step_mm: 10
  min_hold_s: 1.0
  min_points: 3
  clearance_allowance_m: 0.02  # measured clearance error (a thin object's tip is under-sampled): retract this much more
safety:
  head_silent_ms: 300
  odometry_stale_ms: 300
  arm_stale_ms: 500
densify:
  # Approach-long evidence (host/densify/README.md): what the leaving frames saw near the envelope
  # ahead stays in the map until the arm reaches it; it confirms what the window's own frames show
  # (a thin object's earlier returns of its top), never makes or places an obstacle.
  approach_evidence: true
modbus:
  host: 127.0.0.1
  port: 1502
  response_timeout_ms: 100
  cycle_ms: 50
