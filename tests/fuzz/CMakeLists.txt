# Fuzz targets: one fuzz_<name>.cpp per target, each defining LLVMFuzzerTestOneInput
# (docs/fuzzing.md).
#   TADDS_BUILD_FUZZERS=ON (clang): fuzz_<name>, a libFuzzer executable; all of them: target
#     tadds_fuzzers (scripts/fuzz.sh builds and runs them).
#   TADDS_BUILD_TESTS=ON (any compiler): fuzz_<name>_replay, the same function behind
#     replay_main.cpp, run by ctest on corpus/<name>/ and regressions/<name>/ (label fuzz), so
#     the seeds and every input that once crashed stay covered by the normal suite.
set(TADDS_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
if(TADDS_BUILD_FUZZERS)
  add_custom_target(tadds_fuzzers)
endif()

# The fuzzers need three files of the DDS module (QoS profiles, the DDS-Security files they may
# name, the conversions); the rest of it (participants, the alignment node, the monitors) costs
# minutes of instrumented compile that no fuzzer runs. Their sources, with tadds_dds's headers,
# definitions and dependencies; the replays link tadds_dds itself.
if(TADDS_BUILD_FUZZERS AND TADDS_WITH_DDS)
  add_library(tadds_fuzz_dds STATIC EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/src/dds/qos.cpp
                                                    ${PROJECT_SOURCE_DIR}/src/dds/security.cpp
                                                    ${PROJECT_SOURCE_DIR}/src/dds/convert.cpp)
  target_include_directories(tadds_fuzz_dds PUBLIC $<TARGET_PROPERTY:tadds_dds,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(tadds_fuzz_dds PRIVATE $<TARGET_PROPERTY:tadds_dds,COMPILE_DEFINITIONS>)
  target_link_libraries(tadds_fuzz_dds PUBLIC tadds_base tadds_pipeline tadds_config tadds_msgs fastrtps fastcdr
                        PRIVATE fmt::fmt tinyxml2::tinyxml2 OpenSSL::Crypto)
endif()

# tadds_fuzz_target(<name> LIBS <lib>...): the library "DDS" stands for the DDS module (above).
function(tadds_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(src ${TADDS_FUZZ_DIR}/fuzz_${name}.cpp)
  set(fuzz_libs ${F_LIBS})
  set(replay_libs ${F_LIBS})
  list(TRANSFORM fuzz_libs REPLACE "^DDS$" tadds_fuzz_dds)
  list(TRANSFORM replay_libs REPLACE "^DDS$" tadds_dds)
  if(TADDS_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs} tadds_warnings)
    target_include_directories(fuzz_${name} PRIVATE ${TADDS_FUZZ_DIR})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(tadds_fuzzers fuzz_${name})
  endif()
  if(TADDS_BUILD_TESTS)
    add_executable(fuzz_${name}_replay ${src} ${TADDS_FUZZ_DIR}/replay_main.cpp)
    target_link_libraries(fuzz_${name}_replay PRIVATE ${replay_libs} tadds_warnings)
    target_include_directories(fuzz_${name}_replay PRIVATE ${TADDS_FUZZ_DIR})
    foreach(set corpus regressions)
      # Globbed so that a new regression input re-runs CMake and gets its test.
      file(GLOB inputs CONFIGURE_DEPENDS ${TADDS_FUZZ_DIR}/${set}/${name}/*)
      if(inputs)
        add_test(NAME fuzz_${name}_${set} COMMAND fuzz_${name}_replay ${TADDS_FUZZ_DIR}/${set}/${name})
        set_tests_properties(fuzz_${name}_${set} PROPERTIES LABELS fuzz TIMEOUT 300)
      endif()
    endforeach()
  endif()
endfunction()

tadds_fuzz_target(csv_imu LIBS tadds_io)
tadds_fuzz_target(csv_nav LIBS tadds_io)
tadds_fuzz_target(csv_state LIBS tadds_io)
tadds_fuzz_target(csv_simu_truth LIBS tadds_io)
tadds_fuzz_target(yaml_installation LIBS tadds_config tadds_pipeline)
tadds_fuzz_target(yaml_calibration LIBS tadds_config)
tadds_fuzz_target(yaml_scenario LIBS tadds_sim)
if(TADDS_WITH_DDS)
  tadds_fuzz_target(qos LIBS DDS)
  tadds_fuzz_target(cdr_imu LIBS DDS tadds_sim)
  tadds_fuzz_target(cdr_nav LIBS DDS tadds_sim)
  tadds_fuzz_target(cdr_state LIBS DDS tadds_sim)
endif()

# Writes the CDR targets' seed corpora (make_cdr_seeds.cpp); built only when asked for.
if(TADDS_WITH_DDS)
  add_executable(fuzz_make_cdr_seeds EXCLUDE_FROM_ALL make_cdr_seeds.cpp)
  target_link_libraries(fuzz_make_cdr_seeds PRIVATE $<IF:$<TARGET_EXISTS:tadds_fuzz_dds>,tadds_fuzz_dds,tadds_dds>
                                                    tadds_sim tadds_warnings)
endif()
