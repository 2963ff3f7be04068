tadds_add_test(NAME test_rotations SOURCES test_rotations.cpp LIBS tadds_core LABELS core)
tadds_add_test(NAME test_earth SOURCES test_earth.cpp LIBS tadds_core LABELS core)
tadds_add_test(NAME test_mechanization SOURCES test_mechanization.cpp LIBS tadds_core LABELS core)
tadds_add_test(NAME test_conventions SOURCES test_conventions.cpp LIBS tadds_core LABELS core)
