# Sensor head F1 of the full rig (4 heads per end, reference rig): end A, far field (6-27 m ahead), left half of the vault
head_id: F1
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -17, 15]}
  sim: {seed: 11}
odometry:
  driver: sim                  # this head also carries the train's CAN odometry
  rate_hz: 50
