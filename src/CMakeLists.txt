# ---- tadds_core: the math (no Fast DDS) ---------------------------------------------------------
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/tadds/version.hpp @ONLY)

add_library(tadds_core)
add_library(tadds::core ALIAS tadds_core)
set_target_properties(tadds_core PROPERTIES EXPORT_NAME core)
target_include_directories(tadds_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tadds_core PUBLIC cxx_std_17)
target_link_libraries(tadds_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt $<BUILD_INTERFACE:tadds_warnings>)
# Each module adds its sources to tadds_core.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(denoise)
add_subdirectory(filter)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(study)
add_subdirectory(io)

install(TARGETS tadds_core EXPORT taddsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/tadds/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tadds)

# ---- tadds_msgs and tadds_dds: generated type support and the DDS layer -------------------------
if(TADDS_WITH_DDS)
  tadds_generate_idl(TARGET tadds_msgs INCLUDE_PREFIX tadds/msg FILES
    ${PROJECT_SOURCE_DIR}/idl/ImuSample.idl
    ${PROJECT_SOURCE_DIR}/idl/NavSolution.idl
    ${PROJECT_SOURCE_DIR}/idl/AlignmentState.idl)
  add_library(tadds::msgs ALIAS tadds_msgs)
  set_target_properties(tadds_msgs PROPERTIES EXPORT_NAME msgs)
  install(TARGETS tadds_msgs EXPORT taddsTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

  add_library(tadds_dds)
  add_library(tadds::dds ALIAS tadds_dds)
  set_target_properties(tadds_dds PROPERTIES EXPORT_NAME dds)
  target_link_libraries(tadds_dds PUBLIC tadds_core tadds_msgs fastrtps fastcdr
                                  PRIVATE fmt::fmt tinyxml2::tinyxml2 OpenSSL::Crypto
                                  PUBLIC nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tadds_warnings>)
  target_compile_definitions(tadds_dds PRIVATE
    TADDS_SOURCE_QOS_FILE="${TADDS_SOURCE_QOS_DIR}/tadds_qos.xml"
    TADDS_INSTALL_QOS_FILE="${CMAKE_INSTALL_PREFIX}/${TADDS_INSTALL_QOS_DIR}/tadds_qos.xml")
  add_subdirectory(dds)
  add_subdirectory(dds/latency)  # tadds_latency_msgs, tadds_dds_latency (internal, `tadds latency`)
  install(TARGETS tadds_dds EXPORT taddsTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

# ---- tadds_latency: statistics and drivers of `tadds latency`, no DDS (internal) ----------------
add_subdirectory(latency)

# ---- the tadds command-line tool ----------------------------------------------------------------
add_subdirectory(cli)
