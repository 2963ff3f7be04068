# tadds_module(<name> [FOLDER <dir>] SOURCES <src>... [DEPS <module>...] [PRIVATE_LIBS <lib>...]
#              [EXTRA_INCLUDE_DIRS <dir>...])
#
# One module of tadds as a static library target tadds_<name> (exported as tadds::<name>) whose
# public headers are include/tadds/<FOLDER>/*.hpp (FOLDER defaults to <name>), declared as its
# FILE_SET HEADERS. The module graph is enforced by the build: a module compiles against a view of
# the include tree that holds only its own headers and those of the modules it depends on
# (<binary dir>/modules/<name>/include/tadds/<folder> -> the source folder, one link per module),
# so including a header of a module that is not a dependency is a compile error ("No such file").
# DEPS are other tadds modules (PUBLIC: their headers are part of this module's interface).
# NO_INSTALL: an internal module (the latency tool's): not in the global list TADDS_MODULES that
# the install rules take.
function(tadds_module name)
  cmake_parse_arguments(M "NO_INSTALL" "FOLDER" "SOURCES;DEPS;PRIVATE_LIBS;PUBLIC_LIBS;EXTRA_INCLUDE_DIRS" ${ARGN})
  if(NOT M_FOLDER)
    set(M_FOLDER ${name})
  endif()
  set(target tadds_${name})
  set(view ${PROJECT_BINARY_DIR}/modules/${name}/include)
  file(MAKE_DIRECTORY ${view}/tadds)
  set(link ${view}/tadds/${M_FOLDER})
  if(NOT EXISTS ${link})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/tadds/${M_FOLDER} ${link} SYMBOLIC)
  endif()
  file(GLOB headers CONFIGURE_DEPENDS ${link}/*.hpp)

  add_library(${target} STATIC ${M_SOURCES})
  add_library(tadds::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${view} FILES ${headers})
  target_include_directories(${target} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(dir IN LISTS M_EXTRA_INCLUDE_DIRS)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>)
  endforeach()
  target_compile_features(${target} PUBLIC cxx_std_17)
  set(deps)
  foreach(dep IN LISTS M_DEPS)
    list(APPEND deps tadds_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${deps} ${M_PUBLIC_LIBS} PRIVATE ${M_PRIVATE_LIBS}
                        $<BUILD_INTERFACE:tadds_warnings>)
  if(NOT M_NO_INSTALL)
    set_property(GLOBAL APPEND PROPERTY TADDS_MODULES ${target})
  endif()
endfunction()
