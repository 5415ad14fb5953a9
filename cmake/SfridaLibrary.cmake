# sfrida_add_library(<stage> SOURCES src/a.cpp ... [PUBLIC deps...] [PRIVATE deps...])
#
# One stage of the pipeline as a static library: target sfrida_<stage> with the
# alias sfrida::<stage>. Its public headers live in <folder>/include/sfrida/<stage>/
# and its private ones in <folder>/src/. A stage's include folder is on the path
# only of targets that link it, so a source that includes a header of a stage it
# does not link against fails to build: the include graph is the link graph,
# and CMake rejects a cycle in it. docs/architecture.md#targets draws the graph.
function(sfrida_add_library stage)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target sfrida_${stage})
  add_library(${target} STATIC ${L_SOURCES})
  add_library(sfrida::${stage} ALIAS ${target})
  target_include_directories(${target} PUBLIC include PRIVATE src)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE sfrida_warnings ${L_PRIVATE})
endfunction()
