cmake_minimum_required(VERSION 3.25)
project(tadds VERSION 0.1.0 DESCRIPTION "Transfer alignment over DDS" LANGUAGES CXX)

# ---- options ---------------------------------------------------------------------------------
option(TADDS_WITH_DDS "Build the DDS layer (tadds_msgs, tadds_dds) and the DDS subcommands" ON)
option(TADDS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TADDS_BUILD_BENCHMARKS "Build bench/: benchmarks (docs/performance.md), denoise_figures (docs/denoise.md)" OFF)
option(TADDS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
set(TADDS_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. 'address,undefined' (empty: none)")
option(TADDS_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang; instruments the whole build tree)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TaddsWarnings)

# ---- dependencies (Debian 12 packages; scripts/install-deps.sh installs them) ------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
if(TADDS_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_package(tinyxml2 REQUIRED)
  find_package(OpenSSL REQUIRED)  # DDS-Security files are checked before Fast DDS loads them
  include(TaddsIdl)
endif()

# Fuzzing: every target gets libFuzzer's coverage instrumentation and, unless other sanitizers are
# asked for, ASan+UBSan, so that a fault anywhere in the libraries stops the fuzzer at its cause.
if(TADDS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TADDS_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID} "
                        "(${CMAKE_CXX_COMPILER}): configure a build tree of its own with -DCMAKE_CXX_COMPILER=clang++ "
                        "(scripts/fuzz.sh does)")
  endif()
  if(NOT TADDS_SANITIZE)
    set(TADDS_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(TADDS_SANITIZE)
  add_compile_options(-fsanitize=${TADDS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TADDS_SANITIZE})
endif()

# Where the QoS profiles live in the source tree and after installation; the DDS layer looks in
# both (see include/tadds/dds/qos.hpp for the full search order).
set(TADDS_SOURCE_QOS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/qos)
set(TADDS_INSTALL_QOS_DIR ${CMAKE_INSTALL_DATADIR}/tadds/qos)

add_subdirectory(src)

# The denoise tests and the figure harness bench/denoise_figures.cpp share their measurements.
if(TADDS_BUILD_TESTS OR TADDS_BUILD_BENCHMARKS)
  add_subdirectory(tests/denoise/measures)
endif()
if(TADDS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# The fuzz targets (TADDS_BUILD_FUZZERS) and, with the tests, their corpus and regression inputs
# replayed as ordinary tests (label fuzz).
if(TADDS_BUILD_TESTS OR TADDS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(TADDS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- install and the exported package: find_package(tadds) -> tadds::core, tadds::dds ---------
set(TADDS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tadds)
# Headers: each installed library installs its own FILE_SET (src/CMakeLists.txt); nothing else.
install(FILES qos/tadds_qos.xml DESTINATION ${TADDS_INSTALL_QOS_DIR})
install(FILES qos/tadds_latency_qos.xml DESTINATION ${TADDS_INSTALL_QOS_DIR})  # `tadds latency`'s
install(PROGRAMS scripts/security-init.sh scripts/plot_run.py scripts/plot_montecarlo.py scripts/plot_evaluate.py scripts/plot_latency.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tadds/scripts)
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tadds/idl FILES_MATCHING PATTERN "*.idl")
install(EXPORT taddsTargets NAMESPACE tadds:: DESTINATION ${TADDS_CMAKE_DIR})
configure_package_config_file(cmake/taddsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/taddsConfig.cmake
                              INSTALL_DESTINATION ${TADDS_CMAKE_DIR} PATH_VARS TADDS_INSTALL_QOS_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/taddsConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/taddsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/taddsConfigVersion.cmake
        DESTINATION ${TADDS_CMAKE_DIR})
