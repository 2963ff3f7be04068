# The paper's aircraft (Sun & Deng 2009, section 4.1) as an installation file: what an integrator
# knows from the installation drawing and the data sheets, and nothing of the truth. This file is
# exactly config::default_installation() (a test checks it). Units are in every key; every key is
# documented in docs/installation.md. Unknown keys are errors with file:line.
name: paper_pylon

mins:
  rate_hz: 100                 # NavSolution rate; source_id: N to follow one source only
  attitude_sigma_arcmin: 0     # the paper's MINS is error-free
  attitude_noise_arcmin: 0
  velocity_noise_mps: 0

filter:                        # defaults for every station (a station's own filter: overrides them)
  model: vatt30                # the wing model: V&ATT with angular and linear flexure as states
  vel_rate_hz: 5
  att_rate_hz: 20
  propagation_step_s: 0.02
  output_rate_hz: 10

stations:
  - sensor_id: 1
    name: wing_pylon
    rate_hz: 200
    lever_arm_m: [-2.0, 4.5, 0.5]       # nominal r^a from the drawing: aft, right wing, below the MINS
    lever_arm_sigma_m: 0.02             # tolerance, 1 sigma per axis
    mounting_rpy_deg: [0, 0, 0]         # nominal SIMU axes = MINS axes
    mounting_sigma_deg: 1.0             # tolerance of the boresight, 1 sigma per SIMU axis
    grade:                              # paper Table 4
      accel_bias_ug: 200
      accel_noise_ug_rthz: 50
      gyro_bias_dph: 1.0
      gyro_noise_dph_rthz: 1.8
    structure:
      model: flexible                   # wing flexure (docs/simulation.md for the sources)
      angular_flexure_sigma_arcmin: 3   # 2nd-order Markov per axis
      angular_flexure_tau_s: 0.5
      linear_flexure_sigma_m: [0.005, 0.005, 0.01]  # 3rd-order Markov per axis
      linear_flexure_tau_s: 1.0
      vibration:                        # damped resonances in and above the 5-10 Hz motion band
        angular:
          - {frequency_hz: 8, damping: 0.1, sigma_arcmin: 0.2}
          - {frequency_hz: 20, damping: 0.05, sigma_arcmin: 0.1}
        linear:
          - {frequency_hz: 12, damping: 0.1, sigma_mg: 20}
          - {frequency_hz: 25, damping: 0.05, sigma_mg: 20}
