# Two SIMU stations on the C-manoeuvre: a right pylon at 200 Hz and a left wing tip at 100 Hz,
# mounted upside down and turned (nominal mounting), sampled 3.7 ms after the MINS, with a random
# lever-arm error (5 cm tolerance) and a stiffer-but-larger flexure at the tip. The installation is
# embedded; the truth adds each station's misalignment and the tip's sample offset.
name: two_stations
installation:
  name: two_stations
  stations:
    - sensor_id: 1
      name: right_pylon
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
        vibration:
          angular:
            - {frequency_hz: 8, damping: 0.1, sigma_arcmin: 0.2}
            - {frequency_hz: 20, damping: 0.05, sigma_arcmin: 0.1}
          linear:
            - {frequency_hz: 12, damping: 0.1, sigma_mg: 20}
            - {frequency_hz: 25, damping: 0.05, sigma_mg: 20}
    - sensor_id: 2
      name: left_tip
      rate_hz: 100
      lever_arm_m: [-3.0, -7.5, 0.3]
      lever_arm_sigma_m: 0.05
      mounting_rpy_deg: [180, 2, -90]
      mounting_sigma_deg: 1.5
      grade: {accel_bias_ug: 500, accel_noise_ug_rthz: 80, gyro_bias_dph: 3.0, gyro_noise_dph_rthz: 3.0,
              gyro_scale_factor_ppm: 100, accel_scale_factor_ppm: 100}
      structure:
        model: flexible
        angular_flexure_sigma_arcmin: [6, 4, 3]
        angular_flexure_tau_s: [0.4, 1.0, 2.0]
        linear_flexure_sigma_m: [0.01, 0.01, 0.03]
        linear_flexure_tau_s: 1.5
        vibration:
          angular:
            - {frequency_hz: 6, damping: 0.08, sigma_arcmin: [0.4, 0.3, 0.2]}
          linear:
            - {frequency_hz: 10, damping: 0.1, sigma_mg: [30, 30, 50]}
truth:
  - sensor_id: 1
    misalignment_deg: [0.5, 1.0, 1.0]
  - sensor_id: 2
    time_offset_s: 0.0037
    misalignment_deg: [-0.5, 0.8, 1.2]
