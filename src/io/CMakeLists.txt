# io/: CSV files with units in the column names (IMU, navigation, alignment state, simulator truth).
tadds_module(io
  SOURCES csv.cpp imu_csv.cpp nav_csv.cpp state_csv.cpp sim_csv.cpp
  DEPS base pipeline sim
  PRIVATE_LIBS fmt::fmt)
