# Sensor head F4 of the full rig (4 heads per end, reference rig): end A, near field (2.5-6 m ahead), right
head_id: F4
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [1.0, -0.6, 4.5], rpy_deg: [0, -42, -25]}
  sim: {seed: 14}
