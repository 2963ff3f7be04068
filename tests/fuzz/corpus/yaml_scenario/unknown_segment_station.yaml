name: broken
flight:
  segments:
    - {type: loop, duration_s: 3}
truth:
  - sensor_id: 9
