# core/: units, rotations, WGS-84 earth model, strapdown mechanization, Gauss-Markov processes,
# atomic file writes. Depends on Eigen only.
tadds_module(base FOLDER core
  SOURCES core.cpp files.cpp limits.cpp markov.cpp mechanization.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS fmt::fmt
  EXTRA_INCLUDE_DIRS ${PROJECT_BINARY_DIR}/generated)
install(FILES ${PROJECT_BINARY_DIR}/generated/tadds/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tadds)
