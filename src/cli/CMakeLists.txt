add_executable(tadds
  main.cpp
  option_checks.cpp
  cmd_simulate.cpp
  cmd_navigate.cpp
  cmd_denoise.cpp
  cmd_align.cpp
  cmd_montecarlo.cpp
  cmd_evaluate.cpp
  cmd_latency.cpp
  signals.cpp
  supervisor.cpp
  scenario_source.cpp
  align_common.cpp
  scripts.cpp
  dds_options.cpp)
target_link_libraries(tadds PRIVATE tadds_core tadds_latency CLI11::CLI11 fmt::fmt spdlog::spdlog
  nlohmann_json::nlohmann_json tadds_warnings)
target_compile_definitions(tadds PRIVATE TADDS_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
# Every command file includes CLI11 (header-only: ~4 s of parsing each), spdlog and most Fast DDS:
# compiled as a few unity batches they are parsed once per batch instead of once per file.
# (Precompiled headers were slower here: GCC emits the header's pending instantiations in every
# file, 6.5 s for a 60-line file; docs/performance.md.)
option(TADDS_CLI_UNITY "Compile the tadds executable's files in unity batches" ON)
if(TADDS_CLI_UNITY)
  set_target_properties(tadds PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
if(TADDS_WITH_DDS)
  target_sources(tadds PRIVATE cmd_selftest.cpp cmd_echo.cpp cmd_mins.cpp cmd_simu.cpp pacer.cpp
    cmd_align_live.cpp cmd_run.cpp cmd_record.cpp cmd_latency_pipeline.cpp dds_security.cpp cmd_security.cpp)
  target_link_libraries(tadds PRIVATE tadds_dds tadds_latency_dds)
  target_compile_definitions(tadds PRIVATE TADDS_WITH_DDS=1
    TADDS_SECURITY_INIT_SOURCE="${PROJECT_SOURCE_DIR}/scripts/security-init.sh"
    TADDS_SECURITY_INIT_INSTALL="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/tadds/scripts/security-init.sh")
else()
  target_sources(tadds PRIVATE cmd_nodds.cpp)
  # The option structs name topics and profiles (plain strings, tadds/dds/topics.hpp) in every
  # build: a view holding only that header, no Fast DDS.
  set(names_view ${PROJECT_BINARY_DIR}/modules/cli_names/include)
  file(MAKE_DIRECTORY ${names_view}/tadds/dds)
  if(NOT EXISTS ${names_view}/tadds/dds/topics.hpp)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/tadds/dds/topics.hpp ${names_view}/tadds/dds/topics.hpp SYMBOLIC)
  endif()
  target_include_directories(tadds PRIVATE ${names_view})
endif()
install(TARGETS tadds RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
