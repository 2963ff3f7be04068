# config/: the installation file, its tuning into an AlignerConfig, calibration files.
tadds_module(config
  SOURCES calibration.cpp installation.cpp tuning.cpp
  DEPS base filter pipeline
  PRIVATE_LIBS yaml-cpp fmt::fmt)
# The YAML reader and the installation schema, for the other readers of the libraries (the
# scenario file embeds an installation). Internal: not part of any installed interface.
add_library(tadds_config_yaml INTERFACE)
target_include_directories(tadds_config_yaml INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
