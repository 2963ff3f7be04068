stations:
  - sensor_id: 1
    [zeta_arcmin]: [0, 0, 0]
