# Every segment type: a climb, an acceleration, wing rock, an S-weave, a left turn and a descent:
# 117 s at 30.5°N. A harder trajectory for the mechanization and a richer one for alignment.
name: s_weave_climb
seed: 7
start: {lat_deg: 30.5, lon_deg: 114.3, h_m: 3000, heading_deg: 60, speed_mps: 180}
flight:
  angle_of_attack_deg: 4.0
  segments:
    - {type: straight, duration_s: 8}
    - {type: climb, flight_path_deg: 8, transition_s: 3, duration_s: 15}
    - {type: speed, speed_mps: 230, duration_s: 10}
    - {type: wing_rock, amplitude_deg: 10, frequency_hz: 0.5, cycles: 4}
    - {type: s_weave, turn_rate_dps: 4, period_s: 16, cycles: 2}
    - {type: turn, turn_rate_dps: -4, heading_change_deg: 120, roll_s: 2}
    - {type: climb, flight_path_deg: -6, transition_s: 3, duration_s: 12}
