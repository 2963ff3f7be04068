# Tests of the study module (Monte Carlo): they run the simulator and the Aligner.
tadds_add_test(NAME test_study SOURCES test_montecarlo.cpp LIBS tadds_core LABELS study)
tadds_add_test(NAME test_imu_loss SOURCES test_imu_loss.cpp LIBS tadds_core LABELS study)
tadds_add_test(NAME test_evaluate SOURCES test_evaluate.cpp LIBS tadds_core LABELS study)
tadds_add_test(NAME test_denoise_auto SOURCES test_denoise_auto.cpp LIBS tadds_core LABELS study)
