# study module of tadds_core: the Monte Carlo study.
target_sources(tadds_core PRIVATE
  montecarlo.cpp)
