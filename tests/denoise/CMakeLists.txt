# Tests of the denoise module: tadds_add_test(NAME ... SOURCES ... LIBS tadds_core LABELS denoise)
# The measurements behind the figures live in measures/ (tadds_denoise_measures), shared with
# bench/denoise_figures.cpp, which prints them: the tests assert and print nothing.

# Golden vectors from PyWavelets, generated at test time into the build tree (fixture
# denoise_golden). Without /usr/bin/python3 + numpy + pywt the generator test fails (never skips),
# and so does every test that needs its output.
set(TADDS_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Python 3 with numpy and PyWavelets (golden-vector tests)")
if(EXISTS ${TADDS_PYTHON3})
  add_test(NAME denoise_golden_generate
           COMMAND ${TADDS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/pywt_golden.py ${CMAKE_CURRENT_BINARY_DIR}/pywt_golden.txt)
else()
  add_test(NAME denoise_golden_generate
           COMMAND ${CMAKE_COMMAND} "-DMSG=${TADDS_PYTHON3} not found: the denoise golden tests need Python 3 with numpy and PyWavelets (Debian python3-numpy python3-pywt); set TADDS_PYTHON3"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fail.cmake)
endif()
set_tests_properties(denoise_golden_generate PROPERTIES FIXTURES_SETUP denoise_golden LABELS denoise TIMEOUT 120)
tadds_add_test(NAME test_denoise_golden SOURCES test_golden.cpp LIBS tadds_core tadds_denoise_measures
               LABELS denoise PROPERTIES FIXTURES_REQUIRED denoise_golden)
tadds_add_test(NAME test_denoise_streaming SOURCES test_streaming.cpp LIBS tadds_core tadds_denoise_measures
               LABELS denoise)
tadds_add_test(NAME test_denoise_dwt SOURCES test_dwt.cpp LIBS tadds_core tadds_denoise_measures
               LABELS denoise)
tadds_add_test(NAME test_denoise_cascade SOURCES test_cascade.cpp LIBS tadds_core tadds_denoise_measures
               LABELS denoise)
tadds_add_test(NAME test_denoise_simu_bands SOURCES test_simu_bands.cpp LIBS tadds_core tadds_denoise_measures
               LABELS denoise)
tadds_add_test(NAME test_denoise_alloc SOURCES test_alloc.cpp LIBS tadds_core LABELS denoise)
tadds_add_test(NAME test_denoise_cli SOURCES test_cli.cpp LIBS tadds_core LABELS denoise-cli)
add_dependencies(test_denoise_cli tadds)
tadds_add_test(NAME test_denoise_auto_rule SOURCES test_auto_rule.cpp LIBS tadds_core LABELS denoise)
