# Reversing with no head at end B: the train runs end B first at 5 km/h, but only the demo's end A
# heads (F1, F2) run, so nothing is seen ahead of the leading end (as at a tunnel portal, or with the
# end B head blinded or not started). The host must not take an empty zone for a clear path: it
# commands the fail-safe (every actuator retracted) for as long as it moves blind, and the arm passes
# the 10 x 15 x 14 cm bracket (40 mm inside antenna 2 at the working position) retracted.
name: reverse_blind
tunnel: {section: double_track_default, length_m: 120}
motion: {start_chainage_m: 70, speed_kmh: 5, direction: reverse, time_scale: 1}
obstacles:
  - {id: 1, type: raised_object, size_m: [0.10, 0.15, 0.14], on_lining: {chainage_m: 56, angle_deg: 67}}
