# tadds calibration: the static mounting (boresight) of each SIMU station, estimated by transfer
# alignment, with 1-sigma. mounting_rpy_deg: roll/pitch/yaw of the SIMU axes in the MINS axes (3-2-1);
# zeta_arcmin: its correction to the installation's nominal mounting, in the SIMU axes; biases in the
# SIMU axes. Give it back to `tadds align --warm-start` (docs/installation.md).
installation: paper_pylon
written_utc: 2026-12-21T10:35:29Z
stations:
  - sensor_id: x
    name: wing_pylon
    model: vatt30
    t_s: 1
    aligned_s: 0.99500000000000011
    seq: 10
    health_bits: 0
    mounting_rpy_deg: [0.47651679000037545, 0.077415474110678312, 0.0079711870996396293]
    zeta_arcmin: [-28.590679894945701, -4.6468905047174518, -0.4589529563320639]
    zeta_sigma_arcmin: [5.8529170107518356, 4.924264251203665, 59.07698242816334]
    lever_arm_m: [-1.9999988053360638, 4.5, 0.500000853987419]
    lever_arm_error_m: [1.1946639362214739e-06, 0, 8.5398741900277741e-07]
    lever_arm_error_sigma_m: [0.01999999998147443, 0.02, 0.019999999982607351]
    accel_bias_ug: [-1.965119807194345, -0.5083099156892551, 39.898204966974212]
    accel_bias_sigma_ug: [199.98349609267547, 199.98634067423552, 198.96981210886793]
    gyro_bias_dph: [-0.00019460364669029328, 0.0070732318802904101, 0.0020726944488316463]
    gyro_bias_sigma_dph: [0.99999095133665994, 0.99999094943500866, 0.99999112679490365]
