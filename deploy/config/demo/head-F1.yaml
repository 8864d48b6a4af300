# Sensor head F1: end A (leads when travelling forward), looks far ahead at the vault.
head_id: F1
scenario: scenario.yaml        # relative to this file
lidar:
  driver: sim
  # Pitch -17: tilted 17 deg up, so that the field of view's lower edge (12.55 deg below its axis: 4.45 deg up)
  # passes 6.1 m above rail 20 m ahead and a catenary frame's lowest part (6.15-6.35 m) is seen from
  # 20 m. At -20 it entered the view only 10-16 m ahead, too late to clear (frame_seen_late.yaml).
  mount: {xyz_m: [1.0, 0.6, 4.5], rpy_deg: [0, -17, 0]}
  sim: {seed: 11}
odometry:
  driver: sim                  # this head also carries the train's CAN odometry
  rate_hz: 50
