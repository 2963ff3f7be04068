# ---- the math (no Fast DDS): one static library per module, the graph enforced -----------------
# core <- denoise, filter <- pipeline <- config <- sim <- study; io on pipeline and sim.
# Each module sees only the headers of the modules it depends on (cmake/TaddsModule.cmake);
# tadds::core (target tadds_core) is all of them.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/tadds/version.hpp @ONLY)
include(TaddsModule)

add_subdirectory(core)      # tadds_base: units, rotations, earth model, mechanization, Markov processes
add_subdirectory(denoise)   # tadds_denoise
add_subdirectory(filter)    # tadds_filter
add_subdirectory(pipeline)  # tadds_pipeline
add_subdirectory(config)    # tadds_config
add_subdirectory(sim)       # tadds_sim
add_subdirectory(study)     # tadds_study
add_subdirectory(io)        # tadds_io

add_library(tadds_core INTERFACE)
add_library(tadds::core ALIAS tadds_core)
set_target_properties(tadds_core PROPERTIES EXPORT_NAME core)
target_link_libraries(tadds_core INTERFACE tadds_base tadds_denoise tadds_filter tadds_pipeline tadds_config tadds_sim
                                           tadds_study tadds_io)
get_property(tadds_modules GLOBAL PROPERTY TADDS_MODULES)
install(TARGETS ${tadds_modules} tadds_core EXPORT taddsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# ---- tadds_msgs and tadds_dds: generated type support and the DDS layer -------------------------
if(TADDS_WITH_DDS)
  tadds_generate_idl(TARGET tadds_msgs INCLUDE_PREFIX tadds/msg FILES
    ${PROJECT_SOURCE_DIR}/idl/ImuSample.idl
    ${PROJECT_SOURCE_DIR}/idl/NavSolution.idl
    ${PROJECT_SOURCE_DIR}/idl/AlignmentState.idl)
  add_library(tadds::msgs ALIAS tadds_msgs)
  set_target_properties(tadds_msgs PROPERTIES EXPORT_NAME msgs)
  add_subdirectory(dds)  # tadds_dds
  install(TARGETS tadds_msgs tadds_dds EXPORT taddsTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()

# ---- the latency experiment tool (`tadds latency`): its own modules, not installed ---------------
add_subdirectory(latency)  # tadds_latency (no DDS), tadds_latency_dds

# ---- the tadds command-line tool ----------------------------------------------------------------
add_subdirectory(cli)
