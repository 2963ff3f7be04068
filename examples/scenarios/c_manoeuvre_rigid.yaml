# The C-manoeuvre with a rigid wing: no flexure, no vibration, so the filter's model is the true
# one (the filter's NEES test runs on this). Everything not given here is c_manoeuvre.yaml.
name: c_manoeuvre_rigid
installation: ../aircraft/paper_pylon_rigid.yaml
truth:
  - sensor_id: 1
    misalignment_deg: [0.5, 1.0, 1.0]
