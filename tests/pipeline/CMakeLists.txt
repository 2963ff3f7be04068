# Tests of the pipeline module.
tadds_add_test(NAME test_nav_buffer SOURCES test_nav_buffer.cpp LIBS tadds_core LABELS pipeline)
tadds_add_test(NAME test_aligner SOURCES test_aligner.cpp LIBS tadds_core LABELS pipeline)
tadds_add_test(NAME test_vibration_meter SOURCES test_vibration_meter.cpp LIBS tadds_core LABELS pipeline)
# the estimator itself (private header src/pipeline/engine.hpp)
tadds_add_test(NAME test_engine SOURCES test_engine.cpp LIBS tadds_core LABELS pipeline)
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR}/src/pipeline)
