# sfrida_add_test(NAME SOURCES a.cpp b.cpp LIBS lib... [LABELS l...])
function(sfrida_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main sfrida_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SFRIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SFRIDA_EXE="$<TARGET_FILE:sfrida>"
    SFRIDA_VERSION_STRING="${PROJECT_VERSION}")
  add_dependencies(${name} sfrida)
  add_test(NAME ${name} COMMAND ${name})
  set(timeout 600)
  if(T_TIMEOUT)
    set(timeout ${T_TIMEOUT})
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout})
  if(SFRIDA_SANITIZE)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.txt")
  endif()
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

# planner
sfrida_add_test(planner_core_test SOURCES planner/stroke_test.cpp planner/files_test.cpp planner/color_test.cpp LIBS sfrida::planner)
# render
sfrida_add_test(planner_render_test SOURCES planner/render_test.cpp planner/render_gradient_test.cpp LIBS sfrida::planner)
sfrida_add_test(planner_image_losses_test SOURCES planner/image_losses_test.cpp LIBS sfrida::planner)
# objective
# optimize
sfrida_add_test(planner_palette_test SOURCES planner/palette_test.cpp LIBS sfrida::planner)
sfrida_add_test(planner_optimize_test SOURCES planner/optimize_test.cpp LIBS sfrida::planner)
# guidance
sfrida_add_test(guidance_terms_test SOURCES planner/guidance_terms_test.cpp LIBS sfrida::planner)
sfrida_add_test(guidance_audio_test SOURCES planner/guidance_audio_test.cpp LIBS sfrida::planner)
sfrida_add_test(guidance_speech_test SOURCES planner/guidance_speech_test.cpp LIBS sfrida::planner)
sfrida_add_test(guidance_planning_test SOURCES planner/guidance_planning_test.cpp LIBS sfrida::planner)
sfrida_add_test(encode_cli_test SOURCES apps/encode_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner nlohmann_json::nlohmann_json)
# trajectory
sfrida_add_test(otg_random_test SOURCES planner/otg_random_test.cpp LIBS sfrida::planner TIMEOUT 300 LABELS trajectory)
sfrida_add_test(otg_test SOURCES planner/otg_test.cpp LIBS sfrida::planner TIMEOUT 300 LABELS trajectory)
sfrida_add_test(otg_cli_test SOURCES apps/otg_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner LABELS trajectory)
sfrida_add_test(trajectory_file_test SOURCES planner/trajectory_file_test.cpp LIBS sfrida::planner LABELS trajectory)
sfrida_add_test(painting_routine_test SOURCES sim/painting_routine_test.cpp LIBS sfrida::sim TIMEOUT 300 LABELS trajectory)

# sim
sfrida_add_test(sim_runtime_test SOURCES sim/mujoco_runtime_test.cpp LIBS sfrida::sim)
# robot
sfrida_add_test(robot_test SOURCES sim/kinematics_test.cpp sim/ik_test.cpp sim/reach_test.cpp LIBS sfrida::sim)
sfrida_add_test(cli_kin_test SOURCES apps/kin_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner)
# twin
sfrida_add_test(twin_paint_test SOURCES sim/twin_paint_test.cpp LIBS sfrida::sim mujoco::mujoco LABELS twin)
sfrida_add_test(execute_cli_test SOURCES apps/execute_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner nlohmann_json::nlohmann_json LABELS twin)
sfrida_add_test(paint_cli_test SOURCES apps/paint_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner nlohmann_json::nlohmann_json LABELS twin TIMEOUT 900)
# calibrate
sfrida_add_test(calibration_registration_test SOURCES sim/calibration_registration_test.cpp LIBS sfrida::sim)
sfrida_add_test(calibration_fit_test SOURCES sim/calibration_fit_test.cpp LIBS sfrida::sim)
sfrida_add_test(calibration_twin_test SOURCES sim/calibration_twin_test.cpp LIBS sfrida::sim LABELS calibration twin)
sfrida_add_test(calibrate_cli_test SOURCES apps/calibrate_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner)

# apps (the CLI end to end)
sfrida_add_test(cli_bad_input_test SOURCES apps/bad_input_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner)
# cli
sfrida_add_test(plan_cli_test SOURCES apps/plan_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner)
sfrida_add_test(plan_e2e_test SOURCES apps/plan_e2e_test.cpp apps/cli_test_util.cpp LIBS sfrida::planner)

if(SFRIDA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
