# tadds_denoise_measures: the computations behind the denoise figures, linked by the tests in
# tests/denoise (which assert on them) and by bench/denoise_figures.cpp (which prints them).
# Added from the top-level CMakeLists.txt, so the harness builds with the tests off too.
add_library(tadds_denoise_measures STATIC denoise_measures.cpp)
target_include_directories(tadds_denoise_measures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # test_signals.hpp
target_link_libraries(tadds_denoise_measures PUBLIC tadds_core PRIVATE tadds_warnings)
