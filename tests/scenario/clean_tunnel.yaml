# A clean tunnel: a rough lining with its construction joints and nothing else. Every warning here
# is a false alarm.
name: clean_tunnel
tunnel: {section: double_track_default, length_m: 300}
motion: {start_chainage_m: 0, speed_kmh: 10, time_scale: 1}
