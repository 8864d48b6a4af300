# Sensor head F1: end A (leads when travelling forward), looks far ahead at the vault.
head_id: F1
scenario: scenario.yaml        # relative to this file
lidar:
  driver: sim
  mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -20, 0]}   # pitch -20: tilted 20 deg up
  sim: {seed: 11}
odometry:
  driver: sim                  # this head also carries the train's CAN odometry
  rate_hz: 50
