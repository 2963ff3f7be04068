stations:
  - [sensor_id]: 1
