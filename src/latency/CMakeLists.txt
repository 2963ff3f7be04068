# tadds_latency: the DDS-free half of `tadds latency` (statistics, sample store, schedule driver,
# raw UDP baseline, reports, child processes). A ctest checks that it never includes Fast DDS.
# Internal (not installed): the CLI and the tests link it.
find_package(Threads REQUIRED)

tadds_module(latency NO_INSTALL
  SOURCES stats.cpp store.cpp driver.cpp udp.cpp report.cpp plot.cpp environment.cpp process.cpp
  DEPS base
  PUBLIC_LIBS nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_LIBS fmt::fmt)
# The plot script is run where it is (source tree, or installed in share/tadds/scripts).
target_compile_definitions(tadds_latency PRIVATE TADDS_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

if(TADDS_WITH_DDS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/latency_dds ${PROJECT_BINARY_DIR}/src/latency_dds)
endif()
