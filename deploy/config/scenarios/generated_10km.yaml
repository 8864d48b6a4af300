# A generated 10 km tunnel, the full rig's world (deploy/config/full-rig): double track on an 8000 m
# left-hand curve, every obstacle class generated from a seed along the whole length (block by
# block, as the train gets there), a rough lining with a construction joint every 12 m, and a train
# that accelerates to the inspection speed, inspects, stops, and backs up. See firmware/sim/README.md
# for every key.
name: generated_10km
tunnel:
  section: double_track_default
  length_m: 10000
  alignment: {radius_m: 8000, turn: left}
  lining: {reflectivity: 40, roughness_mm: 1.5, joint_spacing_m: 12}
motion:
  start_chainage_m: 100
  direction: forward
  profile:
    - {to_kmh: 5, accel_m_s2: 0.2, hold_s: 600}   # accelerate, then inspect at 5 km/h for 10 min
    - {to_kmh: 0, accel_m_s2: 0.3, hold_s: 10}    # stop
    - {to_kmh: -5, accel_m_s2: 0.2, hold_s: 60}   # back up (end B leads)
    - {to_kmh: 0, accel_m_s2: 0.3}
odometry: {scale_error: 0.005, pulses_per_m: 200, slip_fraction: 0.02}
generator:
  seed: 2024
  raised_objects_per_km: 30
  cables_per_km: 6
  catenary_spacing_m: 50
  anchor_sections_per_km: 1
  niches_per_km: 4
  transitions_per_km: 0.5
