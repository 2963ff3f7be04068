target_sources(tadds_core PRIVATE
  csv.cpp
  imu_csv.cpp
  nav_csv.cpp
  state_csv.cpp
  sim_csv.cpp)
