add_executable(tadds
  main.cpp
  cmd_simulate.cpp
  cmd_navigate.cpp
  cmd_denoise.cpp
  cmd_align.cpp
  cmd_montecarlo.cpp
  cmd_latency.cpp
  signals.cpp
  supervisor.cpp
  scenario_source.cpp
  align_common.cpp
  scripts.cpp
  dds_options.cpp)
target_link_libraries(tadds PRIVATE tadds_core tadds_latency CLI11::CLI11 fmt::fmt spdlog::spdlog tadds_warnings)
target_compile_definitions(tadds PRIVATE TADDS_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
# Every command includes CLI11 (header-only, ~4 s of parsing per file) and most include Eigen,
# spdlog and Fast DDS: parsed once for the executable instead of once per command file.
option(TADDS_CLI_PCH "Precompiled headers for the tadds executable" ON)
if(TADDS_CLI_PCH)
  target_precompile_headers(tadds PRIVATE <CLI/CLI.hpp> <Eigen/Core> <fmt/format.h> <spdlog/spdlog.h>)
endif()
if(TADDS_WITH_DDS)
  target_sources(tadds PRIVATE cmd_selftest.cpp cmd_echo.cpp cmd_mins.cpp cmd_simu.cpp pacer.cpp
    cmd_align_live.cpp cmd_run.cpp cmd_record.cpp cmd_latency_pipeline.cpp dds_security.cpp cmd_security.cpp)
  target_link_libraries(tadds PRIVATE tadds_dds tadds_latency_dds)
  if(TADDS_CLI_PCH)
    target_precompile_headers(tadds PRIVATE <fastdds/dds/domain/DomainParticipant.hpp>
                              <fastdds/dds/publisher/DataWriter.hpp> <fastdds/dds/subscriber/DataReader.hpp>)
  endif()
  target_compile_definitions(tadds PRIVATE TADDS_WITH_DDS=1
    TADDS_SECURITY_INIT_SOURCE="${PROJECT_SOURCE_DIR}/scripts/security-init.sh"
    TADDS_SECURITY_INIT_INSTALL="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/tadds/scripts/security-init.sh")
else()
  target_sources(tadds PRIVATE cmd_nodds.cpp)
endif()
install(TARGETS tadds RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
