# Google Benchmark programs (figures and how to rerun them: docs/performance.md), and one accuracy-figure
# harness, denoise_figures (docs/denoise.md).
# tadds_add_benchmark(NAME <name> SOURCES <src>... LIBS <lib>...)
function(tadds_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark tadds_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE TADDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# One line per benchmark program below.
tadds_add_benchmark(NAME bench_denoise SOURCES bench_denoise.cpp LIBS tadds_core)
tadds_add_benchmark(NAME bench_nav SOURCES bench_nav.cpp LIBS tadds_core)
tadds_add_benchmark(NAME bench_filter SOURCES bench_filter.cpp LIBS tadds_core)

# The accuracy figures of docs/denoise.md: a plain program printing the measurements the denoise
# tests assert on (tests/denoise/measures), not a Google Benchmark. Its default reference file is
# the one the ctest fixture denoise_golden_generate writes into this build tree.
add_executable(denoise_figures denoise_figures.cpp)
target_link_libraries(denoise_figures PRIVATE tadds_denoise_measures tadds_warnings)
target_compile_definitions(denoise_figures PRIVATE
                           TADDS_DENOISE_GOLDEN="${PROJECT_BINARY_DIR}/tests/denoise/pywt_golden.txt")

# The host's floor under the pipeline's latency (docs/performance.md): one thread-to-thread
# hand-over to a sleeping receiver, no DDS; a plain harness printing percentiles (Linux only).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(Threads REQUIRED)
  add_executable(wakeup_floor wakeup_floor.cpp)
  target_link_libraries(wakeup_floor PRIVATE Threads::Threads tadds_warnings)
endif()
