# tadds 0.1.0 simulate: scenario short.yaml (short), seed 3
# every field of the scenario as run (tadds simulate --scenario this-file)
name: short
seed: 3
installation:
  name: paper_pylon
  mins:
    rate_hz: 100
    attitude_sigma_arcmin: 0
    attitude_noise_arcmin: 0
    velocity_noise_mps: 0
  filter:
    model: vatt30
    vel_rate_hz: 5
    att_rate_hz: 20
    propagation_step_s: 0.02
    output_rate_hz: 10
    vel_gate_nis: 21.107516
    att_gate_nis: 21.107516
    max_consecutive_rejects: 10
    mins_wait_s: 1
    imu_max_fill_s: 0.25
    mins_max_gap_s: 0.10000000000000001
    convergence_arcmin: 1
    health_hold_s: 2
  stations:
    - sensor_id: 1
      name: wing_pylon
      rate_hz: 200
      lever_arm_m: [-2, 4.5, 0.5]
      lever_arm_sigma_m: [0.02, 0.02, 0.02]
      mounting_rpy_deg: [0, 0, 0]
      mounting_sigma_deg: [1, 1, 1]
      grade:
        accel_bias_ug: 200
        accel_noise_ug_rthz: 50
        gyro_bias_dph: 1
        gyro_noise_dph_rthz: 1.8
        accel_scale_factor_ppm: 0
        gyro_scale_factor_ppm: 0
        accel_quantum_mps: 0
        gyro_quantum_rad: 0
      structure:
        model: flexible
        angular_flexure_sigma_arcmin: [3, 3, 3]
        angular_flexure_tau_s: [0.5, 0.5, 0.5]
        linear_flexure_sigma_m: [0.0050000000000000001, 0.0050000000000000001, 0.01]
        linear_flexure_tau_s: [1, 1, 1]
        vibration:
          angular:
            - {frequency_hz: 8, damping: 0.10000000000000001, sigma_arcmin: [0.20000000000000001, 0.20000000000000001, 0.20000000000000001]}
            - {frequency_hz: 20, damping: 0.050000000000000003, sigma_arcmin: [0.10000000000000001, 0.10000000000000001, 0.10000000000000001]}
          linear:
            - {frequency_hz: 12, damping: 0.10000000000000001, sigma_mg: [20, 20, 20]}
            - {frequency_hz: 25, damping: 0.050000000000000003, sigma_mg: [20, 20, 20]}
      filter:
        model: vatt30
        vel_rate_hz: 5
        att_rate_hz: 20
        propagation_step_s: 0.02
        output_rate_hz: 10
        vel_gate_nis: 21.107516
        att_gate_nis: 21.107516
        max_consecutive_rejects: 10
        mins_wait_s: 1
        imu_max_fill_s: 0.25
        mins_max_gap_s: 0.10000000000000001
        convergence_arcmin: 1
        health_hold_s: 2
start:
  time_s: 0
  lat_deg: 45
  lon_deg: 126
  h_m: 5000
  heading_deg: 0
  speed_mps: 200
flight:
  angle_of_attack_deg: 3
  segments:
    - {type: straight, duration_s: 1}
mins:
  imu_output: false
  errors:
    attitude_bias_deg: [0, 0, 0]
    attitude_noise_deg: 0
    velocity_bias_mps: [0, 0, 0]
    velocity_noise_mps: 0
    position_noise_m: 0
    rate_noise_dps: 0
    accel_noise_ug: 0
truth:
  - sensor_id: 1
    time_offset_s: 0
    sensors:
      accel_bias_ug: 200
      accel_noise_ug_rthz: 50
      gyro_bias_dph: 1
      gyro_noise_dph_rthz: 1.8
      accel_scale_factor_ppm: 0
      gyro_scale_factor_ppm: 0
      accel_quantum_mps: 0
      gyro_quantum_rad: 0
    structure:
      model: flexible
      angular_flexure_sigma_arcmin: [3, 3, 3]
      angular_flexure_tau_s: [0.5, 0.5, 0.5]
      linear_flexure_sigma_m: [0.0050000000000000001, 0.0050000000000000001, 0.01]
      linear_flexure_tau_s: [1, 1, 1]
      vibration:
        angular:
          - {frequency_hz: 8, damping: 0.10000000000000001, sigma_arcmin: [0.20000000000000001, 0.20000000000000001, 0.20000000000000001]}
          - {frequency_hz: 20, damping: 0.050000000000000003, sigma_arcmin: [0.10000000000000001, 0.10000000000000001, 0.10000000000000001]}
        linear:
          - {frequency_hz: 12, damping: 0.10000000000000001, sigma_mg: [20, 20, 20]}
          - {frequency_hz: 25, damping: 0.050000000000000003, sigma_mg: [20, 20, 20]}
