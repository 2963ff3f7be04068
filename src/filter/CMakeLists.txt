# filter/: state layouts, process model, measurements, the error-state filter.
tadds_module(filter
  SOURCES config.cpp ekf.cpp layout.cpp stats.cpp
  DEPS base
  PRIVATE_LIBS fmt::fmt)
