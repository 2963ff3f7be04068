# examples/scenarios/c_manoeuvre_rigid.yaml with its installation inline, 0.5 s of flight
name: c_manoeuvre_rigid
installation:
  name: paper_pylon_rigid
  filter:
    model: vatt30
  stations:
    - sensor_id: 1
      name: wing_pylon
      rate_hz: 200
      lever_arm_m: [-2.0, 4.5, 0.5]
      lever_arm_sigma_m: 0.02
      mounting_rpy_deg: [0, 0, 0]
      mounting_sigma_deg: 1.0
      grade: {accel_bias_ug: 200, accel_noise_ug_rthz: 50, gyro_bias_dph: 1.0, gyro_noise_dph_rthz: 1.8}
      structure:
        model: rigid
flight:
  segments:
    - {type: turn, turn_rate_dps: 3.0, duration_s: 0.5, roll_s: 0.2}
truth:
  - sensor_id: 1
    misalignment_deg: [0.5, 1.0, 1.0]
