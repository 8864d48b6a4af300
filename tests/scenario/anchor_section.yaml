# An anchor section: contact and messenger wire rise from running height to an anchor on the arch
# in antenna 1's path.
name: anchor_section
tunnel: {section: double_track_default, length_m: 200}
motion: {start_chainage_m: 8, speed_kmh: 10, time_scale: 1}
obstacles:
  - {id: 1, type: anchor_section, anchor: {from_chainage_m: 25, length_m: 20, anchor_angle_deg: 48}}
