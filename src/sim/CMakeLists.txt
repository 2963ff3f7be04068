# sim/: trajectory, MINS/SIMU synthesis, scenario files.
tadds_module(sim
  SOURCES trajectory.cpp scenario.cpp simulate.cpp
  DEPS base config
  PRIVATE_LIBS yaml-cpp fmt::fmt $<BUILD_INTERFACE:tadds_config_yaml>)
