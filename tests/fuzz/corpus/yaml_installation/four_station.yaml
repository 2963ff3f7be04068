# A four-station aircraft: two wing-tip pods (flexible, navigation-grade-ish SIMUs at 200 Hz) and
# two inboard weapon pylons (stiffer, tactical-grade SIMUs at 100 Hz, one mounted turned 90° in
# yaw and upside down). Lever arms and mountings from the installation drawing; tolerances from the
# pylon and pod drawings; grades from the sensors' data sheets.
name: four_station

mins:
  source_id: 1
  rate_hz: 100
  attitude_sigma_arcmin: 0.3
  attitude_noise_arcmin: 0.05
  velocity_noise_mps: 0.01

filter:
  model: vatt30
  vel_rate_hz: 5
  att_rate_hz: 20
  propagation_step_s: 0.02

stations:
  - sensor_id: 11
    name: left_tip
    rate_hz: 200
    lever_arm_m: [-3.0, -7.5, 0.3]
    lever_arm_sigma_m: 0.05
    mounting_rpy_deg: [0, 0, 0]
    mounting_sigma_arcmin: 30
    grade: {accel_bias_ug: 100, accel_noise_ug_rthz: 30, gyro_bias_dph: 0.5, gyro_noise_dph_rthz: 1.0}
    structure:
      model: flexible
      angular_flexure_sigma_arcmin: [6, 4, 3]
      angular_flexure_tau_s: [0.4, 1.0, 2.0]
      linear_flexure_sigma_m: [0.01, 0.01, 0.03]
      linear_flexure_tau_s: 1.5
      vibration:
        angular: [{frequency_hz: 6, damping: 0.08, sigma_arcmin: [0.4, 0.3, 0.2]}]
        linear: [{frequency_hz: 10, damping: 0.1, sigma_mg: [30, 30, 50]}]

  - sensor_id: 12
    name: right_tip
    rate_hz: 200
    lever_arm_m: [-3.0, 7.5, 0.3]
    lever_arm_sigma_m: 0.05
    mounting_rpy_deg: [0, 0, 0]
    mounting_sigma_arcmin: 30
    grade: {accel_bias_ug: 100, accel_noise_ug_rthz: 30, gyro_bias_dph: 0.5, gyro_noise_dph_rthz: 1.0}
    structure:
      model: flexible
      angular_flexure_sigma_arcmin: [6, 4, 3]
      angular_flexure_tau_s: [0.4, 1.0, 2.0]
      linear_flexure_sigma_m: [0.01, 0.01, 0.03]
      linear_flexure_tau_s: 1.5
      vibration:
        angular: [{frequency_hz: 6, damping: 0.08, sigma_arcmin: [0.4, 0.3, 0.2]}]
        linear: [{frequency_hz: 10, damping: 0.1, sigma_mg: [30, 30, 50]}]

  - sensor_id: 21
    name: left_pylon
    rate_hz: 100
    lever_arm_m: [-2.0, -3.5, 0.8]
    lever_arm_sigma_m: 0.02
    mounting_rpy_deg: [0, 0, 0]
    mounting_sigma_deg: 1.0
    grade: {accel_bias_ug: 500, accel_noise_ug_rthz: 80, gyro_bias_dph: 3.0, gyro_noise_dph_rthz: 3.0,
            gyro_scale_factor_ppm: 100, accel_scale_factor_ppm: 100}
    structure:
      model: flexible
      angular_flexure_sigma_arcmin: 2
      angular_flexure_tau_s: 0.5
      linear_flexure_sigma_m: 0.003
      linear_flexure_tau_s: 1.0

  - sensor_id: 22
    name: right_pylon
    rate_hz: 100
    lever_arm_m: [-2.0, 3.5, 0.8]
    lever_arm_sigma_m: 0.02
    mounting_rpy_deg: [180, 0, 90]      # the SIMU is mounted upside down and turned
    mounting_sigma_deg: 1.0
    grade: {accel_bias_ug: 500, accel_noise_ug_rthz: 80, gyro_bias_dph: 3.0, gyro_noise_dph_rthz: 3.0,
            gyro_scale_factor_ppm: 100, accel_scale_factor_ppm: 100}
    structure:
      model: flexible
      angular_flexure_sigma_arcmin: 2
      angular_flexure_tau_s: 0.5
      linear_flexure_sigma_m: 0.003
      linear_flexure_tau_s: 1.0
