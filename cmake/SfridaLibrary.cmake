# sfrida_add_library(<stage> SOURCES src/a.cpp ... [PUBLIC deps...] [PRIVATE deps...]
#                    [EXPORT <set>])
#
# One stage of the pipeline as a static library: target sfrida_<stage> with the
# alias sfrida::<stage>. Its public headers live in <folder>/include/sfrida/<stage>/
# and its private ones in <folder>/src/. A stage's include folder is on the path
# only of targets that link it, so a source that includes a header of a stage it
# does not link against fails to build: the include graph is the link graph,
# and CMake rejects a cycle in it. docs/architecture.md#targets draws the graph.
#
# `cmake --install` puts the library in lib/ and its headers in include/, and
# exports it as sfrida::<stage> in the export set <set> (default sfridaTargets;
# cmake/SfridaPackage.cmake installs the sets and sfridaConfig.cmake,
# docs/architecture.md#using-sfrida-from-cmake). sfrida_warnings is the build's
# own: consumers of the installed library do not get it.
function(sfrida_add_library stage)
  cmake_parse_arguments(L "" "EXPORT" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT L_EXPORT)
    set(L_EXPORT sfridaTargets)
  endif()
  set(target sfrida_${stage})
  add_library(${target} STATIC ${L_SOURCES})
  add_library(sfrida::${stage} ALIAS ${target})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE src)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE $<BUILD_INTERFACE:sfrida_warnings> ${L_PRIVATE})
  if(SFRIDA_SANITIZE)
    # A static library built with the sanitizers needs their runtimes at the
    # final link: in this build, and for a consumer of the installed package.
    target_link_options(${target} INTERFACE -fsanitize=address,undefined)
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${stage})
  install(TARGETS ${target} EXPORT ${L_EXPORT} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
