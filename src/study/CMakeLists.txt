# study/: the Monte Carlo study.
tadds_module(study
  SOURCES montecarlo.cpp
  DEPS base config filter pipeline sim)
