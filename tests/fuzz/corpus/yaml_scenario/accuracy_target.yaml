# The condition of the filter's accuracy target (docs/results.md): the paper's conditions with two
# 3°/s coordinated turns (bank about 47°) and angular flexure σ = 3', τ = 0.5 s. Level throughout
# (no climb leg), linear flexure as in c_manoeuvre.yaml, no vibration modes (the paper models the
# wing's motion by the flexure processes only). The installation is embedded here.
name: accuracy_target
installation:
  name: paper_pylon_no_vibration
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
        model: flexible
        angular_flexure_sigma_arcmin: 3
        angular_flexure_tau_s: 0.5
        linear_flexure_sigma_m: [0.005, 0.005, 0.01]
        linear_flexure_tau_s: 1.0
flight:
  segments:
    - {type: straight, duration_s: 10}
    - {type: turn, turn_rate_dps: 3.0, heading_change_deg: 90, roll_s: 3}
    - {type: straight, duration_s: 10}
    - {type: turn, turn_rate_dps: 3.0, heading_change_deg: 90, roll_s: 3}
    - {type: straight, duration_s: 30}
truth:
  - sensor_id: 1
    misalignment_deg: [0.5, 1.0, 1.0]
