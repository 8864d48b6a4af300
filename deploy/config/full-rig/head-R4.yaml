# Sensor head R4 of the full rig (4 heads per end, reference rig): end B, near field, right
head_id: R4
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [-1.0, 0.6, 4.5], rpy_deg: [0, -42, -155]}
  sim: {seed: 24}
