# Tests of the pipeline module.
tadds_add_test(NAME test_nav_buffer SOURCES test_nav_buffer.cpp LIBS tadds_core LABELS pipeline)
tadds_add_test(NAME test_aligner SOURCES test_aligner.cpp LIBS tadds_core LABELS pipeline)
tadds_add_test(NAME test_vibration_meter SOURCES test_vibration_meter.cpp LIBS tadds_core LABELS pipeline)
