tadds_add_test(NAME test_csv SOURCES test_csv.cpp LIBS tadds_core LABELS io)
tadds_add_test(NAME test_file_safety SOURCES test_file_safety.cpp LIBS tadds_core LABELS io)
