tadds_add_test(NAME test_dds_smoke SOURCES test_dds_smoke.cpp LIBS tadds_dds LABELS dds)
tadds_add_test(NAME test_qos_profiles SOURCES test_qos_profiles.cpp LIBS tadds_dds LABELS dds)
tadds_add_test(NAME test_latency_dds SOURCES test_latency_dds.cpp LIBS tadds_latency_dds fmt::fmt LABELS dds-latency)
# Labels: one per test (gtest_discover_tests cannot pass a list); ctest -L matches regexes,
# so dds-latency is selected by -L dds and by -L latency.
# Starts and kills `tadds latency` processes and checks /dev/shm: one at a time.
tadds_add_test(NAME test_latency_processes SOURCES test_latency_processes.cpp LIBS tadds_latency fmt::fmt
               LABELS dds-latency PROPERTIES RESOURCE_LOCK tadds_latency_dev_shm)
add_dependencies(test_latency_processes tadds)
tadds_add_test(NAME test_alignment_node SOURCES test_alignment_node.cpp LIBS tadds_dds tadds_sim LABELS dds)
tadds_add_test(NAME test_shm_hygiene SOURCES test_shm_hygiene.cpp LIBS tadds_dds LABELS dds)
