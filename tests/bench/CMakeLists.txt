# Google Benchmark programs; not run by ctest (tests never assert times).
function(sfrida_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main sfrida_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SFRIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# render
sfrida_add_bench(render_bench SOURCES render_bench.cpp LIBS sfrida::objective)
# robot
sfrida_add_bench(robot_bench SOURCES robot_bench.cpp LIBS sfrida::robot)
# otg
# The frozen pre-issue-15 OTG (tests/bench/otg_baseline/), for before/after ratios.
add_library(otg_baseline STATIC otg_baseline/otg_profile.cpp otg_baseline/otg_sync.cpp)
target_link_libraries(otg_baseline PRIVATE sfrida_warnings)
sfrida_add_bench(otg_bench SOURCES otg_bench.cpp LIBS sfrida::otg otg_baseline)
# A plain program (no Google Benchmark) for callgrind's instruction counts.
add_executable(otg_count otg_count.cpp)
target_link_libraries(otg_count PRIVATE sfrida::otg otg_baseline sfrida_warnings)
target_include_directories(otg_count PRIVATE ${PROJECT_SOURCE_DIR}/tests)
sfrida_add_bench(painting_routine_bench SOURCES painting_routine_bench.cpp LIBS sfrida::motion)
# guidance
sfrida_add_bench(guidance_bench SOURCES guidance_bench.cpp LIBS sfrida::guidance sfrida::optimize)
# twin
sfrida_add_bench(twin_bench SOURCES twin_bench.cpp LIBS sfrida::twin)
# The varied sound set's survey (a plain program: prints the held-out figures).
add_executable(sound_survey sound_survey.cpp)
target_link_libraries(sound_survey PRIVATE sfrida::guidance sfrida::optimize sfrida_warnings)
target_include_directories(sound_survey PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# TorchScript plug-ins: one planner iteration with a ViT-B/32-sized image
# encoder (made at run time by make_vit_b32.py, ~350 MB, into the build
# folder; never by ctest) and the analytic encoder's.
if(SFRIDA_WITH_TORCH)
  add_executable(torch_bench torch_bench.cpp)
  target_link_libraries(torch_bench PRIVATE sfrida::torch sfrida::optimize benchmark::benchmark sfrida_warnings)
  target_compile_definitions(torch_bench PRIVATE
    SFRIDA_BENCH_MODELS="${CMAKE_CURRENT_BINARY_DIR}/torch_bench_models"
    SFRIDA_BENCH_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/make_vit_b32.py"
    SFRIDA_SYSTEM_PYTHON="${SFRIDA_SYSTEM_PYTHON}")
endif()
# The emotion survey (a plain program: prints the nine emotions' figures).
add_executable(emotion_survey emotion_survey.cpp)
target_link_libraries(emotion_survey PRIVATE sfrida::guidance sfrida::optimize sfrida_warnings)
target_include_directories(emotion_survey PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Speech tone on held-out voices (a plain program: prints the pair orderings).
add_executable(speech_tone_survey speech_tone_survey.cpp)
target_link_libraries(speech_tone_survey PRIVATE sfrida::guidance sfrida_warnings)
