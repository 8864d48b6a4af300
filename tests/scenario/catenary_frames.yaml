# Catenary frames (cantilevers hanging from the vault over the track) at two positions.
name: catenary_frames
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 10, time_scale: 1}
obstacles:
  - {id: 1, type: catenary_frame, cantilever: {chainage_m: 31}}
  - {id: 2, type: catenary_frame, cantilever: {chainage_m: 45, base_angle_deg: 58, arm_z_m: 6.5}}
