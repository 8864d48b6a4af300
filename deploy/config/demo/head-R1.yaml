# Sensor head R1: end B (leads when reversing), looks back along the vault.
head_id: R1
scenario: scenario.yaml
lidar:
  driver: sim
  mount: {xyz_m: [-1.0, 0.0, 4.5], rpy_deg: [0, -17, 180]}   # tilted 17 deg up, as F1 (see there)
  sim: {seed: 21}
