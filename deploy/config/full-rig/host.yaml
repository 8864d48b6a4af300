# tg-host for the full rig: eight heads (four per end, as on the reference rig), the demo's envelope
# and the simulated arm controller on loopback port 1502.
heads:
  - {id: F1, end: A}
  - {id: F2, end: A}
  - {id: F3, end: A}
  - {id: F4, end: A}
  - {id: R1, end: B}
  - {id: R2, end: B}
  - {id: R3, end: B}
  - {id: R4, end: B}
roi:
  max_range_m: 40
  keep_box: {min_m: [-30, -8, -1], max_m: [30, 8, 10]}
  exclude_boxes:
    - {name: car_body, min_m: [-13, -1.7, -0.3], max_m: [13, 1.7, 4.45]}
    - {name: arm, min_m: [-1.0, -3.0, 4.45], max_m: [1.0, 3.0, 8.6]}
envelope:
  margin_m: 0.03
  monitor_band_m: 0.06         # lining is 0.10 from the antennas: keep the band inside that gap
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
decision:
  step_mm: 10
  min_hold_s: 1.0
  min_points: 3
safety:
  head_silent_ms: 300
  odometry_stale_ms: 300
  arm_stale_ms: 500
modbus:
  host: 127.0.0.1
  port: 1502
  response_timeout_ms: 100
  cycle_ms: 50
