# Sensor head R2 of the full rig (4 heads per end, reference rig): end B, far field, right half
head_id: R2
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [-1.0, 0.6, 4.5], rpy_deg: [0, -17, -165]}
  sim: {seed: 22}
