# The four-station aircraft (examples/aircraft/four_station.yaml) on the C-manoeuvre: every
# station's misalignment, lever-arm error and sensor biases are drawn per seed from the
# installation's tolerances and grades; the MINS has the errors its installation entry states.
name: four_stations
installation: ../aircraft/four_station.yaml
mins:
  errors:
    attitude_bias_deg: [0.003, -0.004, 0.005]
    attitude_noise_deg: 0.0008
    velocity_noise_mps: 0.01
