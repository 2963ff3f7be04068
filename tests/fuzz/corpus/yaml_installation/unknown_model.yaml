# The paper's pylon station on a rigid mount: no flexure, no vibration (the filter's model is then
# the true one; the NEES tests run on it). Everything else as paper_pylon.yaml.
name: paper_pylon_rigid
filter:
  model: vatt99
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
