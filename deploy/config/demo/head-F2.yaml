# Sensor head F2: end A, looks steeply up at the vault just ahead of the arm (2.5-6 m).
head_id: F2
scenario: scenario.yaml
lidar:
  driver: sim
  mount: {xyz_m: [1.0, -0.6, 4.5], rpy_deg: [0, -42, 0]}
  sim: {seed: 12}
