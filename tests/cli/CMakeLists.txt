# Tests of the tadds command line (run the built executable).
tadds_add_test(NAME test_cli SOURCES test_cli.cpp LIBS tadds_core LABELS cli)
if(TADDS_WITH_DDS)
  target_compile_definitions(test_cli PRIVATE TADDS_TEST_WITH_DDS=1)
endif()
tadds_add_test(NAME test_cli_align SOURCES test_cli_align.cpp LIBS tadds_core LABELS cli)
add_dependencies(test_cli_align tadds)
if(TADDS_WITH_DDS)
  # Starts `tadds run` (three more processes each): one at a time.
  tadds_add_test(NAME test_e2e_processes SOURCES test_e2e_processes.cpp LIBS tadds_core nlohmann_json::nlohmann_json LABELS dds
                 PROPERTIES RESOURCE_LOCK tadds_e2e_processes)
  add_dependencies(test_e2e_processes tadds)
endif()
# Hostile inputs and faults of the file commands (read errors by an LD_PRELOAD shim).
add_library(tadds_fault_shim MODULE fault_shim.cpp)
target_link_libraries(tadds_fault_shim PRIVATE ${CMAKE_DL_LIBS})
tadds_add_test(NAME test_cli_faults SOURCES test_cli_faults.cpp LIBS tadds_core LABELS cli)
target_compile_definitions(test_cli_faults PRIVATE TADDS_FAULT_SHIM="$<TARGET_FILE:tadds_fault_shim>")
add_dependencies(test_cli_faults tadds tadds_fault_shim)
if(TADDS_WITH_DDS)
  # kill -9 and restart of every role as processes (about 1 min): one at a time with the e2e tests.
  tadds_add_test(NAME test_soak SOURCES test_soak.cpp LIBS tadds_core LABELS soak
                 PROPERTIES RESOURCE_LOCK tadds_e2e_processes TIMEOUT 300)
  add_dependencies(test_soak tadds)
endif()
