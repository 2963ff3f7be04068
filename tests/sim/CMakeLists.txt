# Tests of the sim module.
tadds_add_test(NAME test_trajectory SOURCES test_trajectory.cpp LIBS tadds_core LABELS sim)
tadds_add_test(NAME test_simulate SOURCES test_simulate.cpp LIBS tadds_core LABELS sim)
tadds_add_test(NAME test_sim_statistics SOURCES test_sim_statistics.cpp LIBS tadds_core LABELS sim)
tadds_add_test(NAME test_scenario SOURCES test_scenario.cpp LIBS tadds_core LABELS sim)
tadds_add_test(NAME test_cli_sim SOURCES test_cli_sim.cpp LIBS tadds_core LABELS sim-cli)
add_dependencies(test_cli_sim tadds)
tadds_add_test(NAME test_sensor_disturbance SOURCES test_sensor_disturbance.cpp LIBS tadds_core LABELS sim)
