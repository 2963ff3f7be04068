# Zero-copy IMU probe: a standalone harness, not part of the tadds build (docs/performance.md,
# "Zero copy for the IMU"). Types are generated at build time by fastddsgen, as in the main build.
#   cmake -S bench/zero_copy -B build-zc -DCMAKE_BUILD_TYPE=Release && cmake --build build-zc -j1
cmake_minimum_required(VERSION 3.16)
project(tadds_zero_copy_probe CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(types)
# the plain, unkeyed probe type, and the project's keyed ImuSample (the probe shows why data
# sharing refuses it)
foreach(idl ${CMAKE_CURRENT_SOURCE_DIR}/ZcImu.idl ${CMAKE_CURRENT_SOURCE_DIR}/../../idl/ImuSample.idl)
  get_filename_component(name ${idl} NAME_WE)
  add_custom_command(OUTPUT ${gen}/${name}.cxx ${gen}/${name}PubSubTypes.cxx
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
                     COMMAND ${FASTDDSGEN} -replace -d ${gen} ${idl}
                     DEPENDS ${idl} VERBATIM)
  list(APPEND types ${gen}/${name}.cxx ${gen}/${name}PubSubTypes.cxx)
endforeach()
add_executable(zc_bench src/zc_bench.cpp ${types})
target_include_directories(zc_bench PRIVATE ${gen})
target_compile_options(zc_bench PRIVATE -Wall -Wextra)
target_link_libraries(zc_bench PRIVATE fastrtps fastcdr pthread)
