target_sources(tadds_core PRIVATE
  core.cpp
  files.cpp
  markov.cpp
  mechanization.cpp)
