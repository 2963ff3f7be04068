# filter module of tadds_core: state layouts, process model, measurements, error-state filter.
target_sources(tadds_core PRIVATE
  config.cpp
  ekf.cpp
  layout.cpp
  stats.cpp)
