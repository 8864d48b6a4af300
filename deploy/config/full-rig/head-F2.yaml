# Sensor head F2 of the full rig (4 heads per end, reference rig): end A, far field (6-27 m ahead), right half of the vault
head_id: F2
scenario: ../scenarios/generated_10km.yaml
lidar:
  driver: sim
  mount: {xyz_m: [1.0, -0.6, 4.5], rpy_deg: [0, -17, -15]}
  sim: {seed: 12}
