# The multi-host lab on network namespaces (scripts/lab.sh): root only, skipped otherwise. One
# test at a time: each builds namespaces and runs three roles flat out or in step.
tadds_add_test(NAME test_lab SOURCES test_lab.cpp LIBS tadds_core LABELS lab PROPERTIES RESOURCE_LOCK tadds_lab
               TIMEOUT 400)
target_include_directories(test_lab PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_lab PRIVATE TADDS_CYCLONE_MONITOR="$<TARGET_FILE:cyclone_monitor>")
add_dependencies(test_lab tadds cyclone_monitor)
