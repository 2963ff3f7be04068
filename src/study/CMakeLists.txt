# study/: the Monte Carlo study.
tadds_module(study
  SOURCES montecarlo.cpp evaluate.cpp
  DEPS base config filter pipeline sim)
