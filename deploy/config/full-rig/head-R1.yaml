# Sensor head R1 of the full rig (4 heads per end, reference rig): end B, far field, left half of the vault seen travelling in reverse
head_id: R1
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [-1.0, -0.6, 4.5], rpy_deg: [0, -17, 165]}
  sim: {seed: 21}
