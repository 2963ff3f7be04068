# config module of tadds_core: the installation file, its tuning into an AlignerConfig, calibration files.
target_sources(tadds_core PRIVATE
  calibration.cpp
  installation.cpp
  tuning.cpp)
