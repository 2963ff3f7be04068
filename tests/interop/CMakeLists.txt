# Interoperability with a second DDS vendor: Cyclone DDS compiles the same idl/*.idl with its own
# idlc and exchanges every tadds type with Fast DDS over loopback.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET tadds_cyclone_types DEFAULT_EXTENSIBILITY final FILES
  ${PROJECT_SOURCE_DIR}/idl/ImuSample.idl
  ${PROJECT_SOURCE_DIR}/idl/NavSolution.idl
  ${PROJECT_SOURCE_DIR}/idl/AlignmentState.idl)
enable_language(C)
add_executable(cyclone_echo cyclone_echo.c)
target_link_libraries(cyclone_echo PRIVATE tadds_cyclone_types CycloneDDS::ddsc)
# The lab's mixed-vendor monitor host (scripts/lab.sh --monitor).
add_executable(cyclone_monitor cyclone_monitor.c)
target_link_libraries(cyclone_monitor PRIVATE tadds_cyclone_types CycloneDDS::ddsc m)

tadds_add_test(NAME test_interop_cyclone SOURCES test_interop_cyclone.cpp LIBS tadds_dds LABELS dds-interop)
target_compile_definitions(test_interop_cyclone PRIVATE
  TADDS_CYCLONE_ECHO="$<TARGET_FILE:cyclone_echo>"
  TADDS_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone_loopback.xml")
add_dependencies(test_interop_cyclone cyclone_echo)
