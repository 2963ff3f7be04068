# sim module of tadds_core: trajectory, MINS/SIMU synthesis, scenario files.
target_sources(tadds_core PRIVATE
  trajectory.cpp
  scenario.cpp
  simulate.cpp)
