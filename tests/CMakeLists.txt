# Test helper: tadds_add_test(NAME <name> SOURCES <src>... LIBS <lib>... [LABELS <label>]
#                             [PROPERTIES <ctest property> <value>...])
# PROPERTIES go to every discovered test (e.g. FIXTURES_REQUIRED <fixture>).
# One label per test: a list of labels does not survive gtest_discover_tests (it splits it);
# name sub-groups "dds-latency", "dds-interop" so that -L dds still matches them.
set(TADDS_TEST_COMMON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/common)
function(tadds_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main tadds_warnings)
  target_include_directories(${ARG_NAME} PRIVATE ${TADDS_TEST_COMMON_DIR})
  target_compile_definitions(${ARG_NAME} PRIVATE
    TADDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TADDS_BINARY_DIR="${PROJECT_BINARY_DIR}"
    TADDS_CLI="$<TARGET_FILE:tadds>")
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}" ${ARG_PROPERTIES})
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(denoise)
add_subdirectory(filter)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(study)
add_subdirectory(io)
add_subdirectory(latency)
add_subdirectory(cli)
option(TADDS_BUILD_INTEROP_TESTS "Fast DDS <-> Cyclone DDS interoperability tests (needs cyclonedds-dev)" ON)
if(TADDS_WITH_DDS)
  add_subdirectory(dds)
  add_subdirectory(security)
  if(TADDS_BUILD_INTEROP_TESTS)
    add_subdirectory(interop)
    option(TADDS_BUILD_LAB_TESTS "Multi-host lab tests on network namespaces (run as root; skipped otherwise)" ON)
    if(TADDS_BUILD_LAB_TESTS)
      add_subdirectory(lab)
    endif()
  endif()
endif()

# The math library must not depend on Fast DDS: no include of it anywhere in its sources.
add_test(NAME core_has_no_dds_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_dds.cmake)
set_tests_properties(core_has_no_dds_include PROPERTIES LABELS "core;lint")

# Every repository path the docs, the README and the code's comments name exists.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME named_paths_exist COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-paths.py
                                          ${PROJECT_SOURCE_DIR})
  set_tests_properties(named_paths_exist PROPERTIES LABELS "lint")
endif()

# find_package(tadds) from an install prefix: a consumer project builds and runs.
if(TADDS_WITH_DDS)
  add_test(NAME package_consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(package_consumer PROPERTIES LABELS "package" TIMEOUT 300 RUN_SERIAL TRUE)
  # The embedding API: an application's own DomainParticipant hosts the alignment node.
  add_test(NAME package_embed
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} embed)
  set_tests_properties(package_embed PROPERTIES LABELS "package" TIMEOUT 300 RUN_SERIAL TRUE)
endif()
