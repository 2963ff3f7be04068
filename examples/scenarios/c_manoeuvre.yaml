# The paper's simulation conditions (Sun & Deng 2009, section 4.1; docs/ALGORITHM.md), as run by
# `tadds simulate --scenario examples/scenarios/c_manoeuvre.yaml --out DIR`. This file is exactly
# the built-in sim::default_scenario() (a test checks it). Units are in every key; SI and radians
# inside. Omitted keys take these same defaults; unknown keys are errors. Format: docs/simulation.md.
#
# The installation (what the filter knows) is the aircraft's file; this file adds only the truth:
# the flight, the MINS's output errors and what the installation's tolerances do not say.
name: c_manoeuvre
seed: 1
installation: ../aircraft/paper_pylon.yaml   # relative to this file; or the installation itself, inline

start:
  time_s: 0
  lat_deg: 45.0
  lon_deg: 126.0
  h_m: 5000
  heading_deg: 0          # north
  speed_mps: 200          # the paper's 200 m/s

flight:
  angle_of_attack_deg: 3.0   # at 1 g; grows with the load factor in the turns
  segments:
    # straight first ~10 s: roll and pitch become observable through gravity
    - {type: straight, duration_s: 10}
    # heading changes from 10 s on: a 90° coordinated right turn at 3°/s (bank 46.9°), 33 s
    - {type: turn, turn_rate_dps: 3.0, heading_change_deg: 90, roll_s: 3}
    # straight leg with a gentle climb, so pitch changes too (the paper's Fig. 4)
    - {type: climb, flight_path_deg: 3.0, transition_s: 3, duration_s: 10}
    # second identical turn: heading 180° at 86 s (the "C")
    - {type: turn, turn_rate_dps: 3.0, heading_change_deg: 90, roll_s: 3}
    - {type: straight, duration_s: 10}

mins:
  imu_output: false       # true: also mins_imu.csv (the MINS's own increments)
  errors:                 # the paper's MINS is error-free
    attitude_bias_deg: [0, 0, 0]
    attitude_noise_deg: 0
    velocity_bias_mps: [0, 0, 0]
    velocity_noise_mps: 0
    position_noise_m: 0
    rate_noise_dps: 0
    accel_noise_ug: 0

truth:                    # per station; what is not given follows the installation
  - sensor_id: 1
    time_offset_s: 0
    # zeta_stat fixed at the paper's roll 0.5°, pitch 1.0°, yaw 1.0°: a 0.5-1 sigma draw of the
    # installation's 1° tolerance. The lever-arm error and the sensor biases are drawn per seed
    # from the installation's lever-arm tolerance and sensor grade; the flexure and vibration are
    # those of its structural model.
    misalignment_deg: [0.5, 1.0, 1.0]
