# Tests of the config module: installation files, tuning, calibration files.
tadds_add_test(NAME test_config SOURCES test_installation.cpp test_tuning.cpp test_calibration.cpp LIBS tadds_core
               LABELS config)
