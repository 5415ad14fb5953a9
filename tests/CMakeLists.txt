# sfrida_add_test(NAME SOURCES a.cpp b.cpp LIBS lib... [LABELS l...] [RUNS_CLI])
# RUNS_CLI: the suite runs the sfrida program, so it is built first (only
# those suites wait for the whole program).
function(sfrida_add_test name)
  cmake_parse_arguments(T "RUNS_CLI" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main sfrida_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SFRIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SFRIDA_EXE="$<TARGET_FILE:sfrida>"
    SFRIDA_VERSION_STRING="${PROJECT_VERSION}")
  if(T_RUNS_CLI)
    add_dependencies(${name} sfrida)
  endif()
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

# Label sanitized_ci: the suites .ci/run runs under ASan + UBSan (the readers
# of outside input, the bad-input CLI and the twin's paint; docs/reliability.md#sanitizers).

# Suites mirror the libraries: tests/<library>/<stage>/, each linking only the
# stage it tests (so a suite also checks that its stage stands on its own).

# planner
sfrida_add_test(planner_core_test SOURCES planner/core/color_test.cpp planner/core/thread_pool_test.cpp planner/core/image_test.cpp planner/core/csv_test.cpp planner/core/atomic_file_test.cpp planner/core/range_test.cpp planner/core/exp_reproducible_test.cpp planner/stroke/stroke_test.cpp planner/stroke/files_test.cpp LIBS sfrida::stroke LABELS sanitized_ci)
sfrida_add_test(planner_render_test SOURCES planner/stroke/render_test.cpp planner/stroke/render_gradient_test.cpp LIBS sfrida::stroke)
sfrida_add_test(planner_palette_test SOURCES planner/stroke/palette_test.cpp LIBS sfrida::stroke LABELS sanitized_ci)
sfrida_add_test(planner_image_losses_test SOURCES planner/objective/image_losses_test.cpp LIBS sfrida::objective)
# It checks the structure term's private window (planner/objective/src/gaussian_window.hpp).
target_include_directories(planner_image_losses_test PRIVATE ${PROJECT_SOURCE_DIR}/planner/objective/src)
sfrida_add_test(planner_optimize_test SOURCES planner/optimize/optimize_test.cpp LIBS sfrida::optimize)
sfrida_add_test(guidance_terms_test SOURCES planner/guidance/guidance_terms_test.cpp LIBS sfrida::guidance)
# It checks the analysis frame's private row conversion (planner/guidance/src/guidance_frame.hpp).
target_include_directories(guidance_terms_test PRIVATE ${PROJECT_SOURCE_DIR}/planner/guidance/src)
sfrida_add_test(guidance_audio_test SOURCES planner/guidance/guidance_audio_test.cpp LIBS sfrida::guidance LABELS sanitized_ci)
sfrida_add_test(guidance_speech_test SOURCES planner/guidance/guidance_speech_test.cpp LIBS sfrida::guidance)
sfrida_add_test(guidance_planning_test SOURCES planner/guidance/guidance_planning_test.cpp LIBS sfrida::guidance sfrida::optimize)
sfrida_add_test(sound_set_survey_test SOURCES planner/guidance/sound_set_survey_test.cpp LIBS sfrida::guidance)

# sim: otg (a leaf: the suite links nothing else of ours)
sfrida_add_test(otg_random_test SOURCES sim/otg/otg_random_test.cpp LIBS sfrida::otg TIMEOUT 300 LABELS trajectory)
sfrida_add_test(otg_test SOURCES sim/otg/otg_test.cpp LIBS sfrida::otg TIMEOUT 300 LABELS sanitized_ci trajectory)
sfrida_add_test(otg_blocked_test SOURCES sim/otg/otg_blocked_test.cpp LIBS sfrida::otg TIMEOUT 300 LABELS trajectory)
# sim: robot, motion
sfrida_add_test(robot_test SOURCES sim/robot/kinematics_test.cpp sim/robot/ik_test.cpp sim/robot/reach_test.cpp LIBS sfrida::robot sfrida::render)
sfrida_add_test(trajectory_file_test SOURCES sim/motion/trajectory_file_test.cpp LIBS sfrida::motion LABELS sanitized_ci trajectory)
sfrida_add_test(painting_routine_test SOURCES sim/motion/painting_routine_test.cpp LIBS sfrida::motion TIMEOUT 300 LABELS trajectory)
# sim: render, capture, twin, calibration
sfrida_add_test(sim_runtime_test SOURCES sim/render/mujoco_runtime_test.cpp sim/render/offscreen_renderer_test.cpp LIBS sfrida::render)
sfrida_add_test(calibration_registration_test SOURCES sim/capture/calibration_registration_test.cpp LIBS sfrida::capture)
sfrida_add_test(twin_paint_test SOURCES sim/twin/twin_paint_test.cpp sim/twin/paint_buffer_test.cpp sim/twin/paint_thread_test.cpp LIBS sfrida::twin LABELS sanitized_ci twin)
sfrida_add_test(twin_control_test SOURCES sim/twin/twin_control_test.cpp LIBS sfrida::twin LABELS twin)
sfrida_add_test(twin_video_test SOURCES sim/twin/twin_video_test.cpp LIBS sfrida::twin LABELS twin)
sfrida_add_test(calibration_fit_test SOURCES sim/calibration/calibration_fit_test.cpp LIBS sfrida::calibration)
sfrida_add_test(stroke_shape_test SOURCES sim/calibration/stroke_shape_test.cpp LIBS sfrida::calibration LABELS twin TIMEOUT 900)
sfrida_add_test(calibration_twin_test SOURCES sim/calibration/calibration_twin_test.cpp LIBS sfrida::calibration LABELS calibration twin)

# apps: the sfrida program end to end (cli_test_util runs it and reads its files)
sfrida_add_test(encode_cli_test SOURCES apps/encode_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI)
sfrida_add_test(otg_cli_test SOURCES apps/otg_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::motion LABELS trajectory RUNS_CLI)
sfrida_add_test(cli_kin_test SOURCES apps/kin_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::stroke RUNS_CLI)
sfrida_add_test(execute_cli_test SOURCES apps/execute_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp LIBS sfrida::core LABELS twin RUNS_CLI)
sfrida_add_test(paint_cli_test SOURCES apps/paint_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp LIBS sfrida::core LABELS twin TIMEOUT 900 RUNS_CLI)
sfrida_add_test(calibrate_cli_test SOURCES apps/calibrate_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp apps/sweep_test_util.cpp LIBS sfrida::stroke RUNS_CLI)
sfrida_add_test(sweep_cli_test SOURCES apps/sweep_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp apps/sweep_test_util.cpp LIBS sfrida::stroke RUNS_CLI)
sfrida_add_test(cli_bad_input_test SOURCES apps/bad_input_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI LABELS sanitized_ci)
sfrida_add_test(plan_cli_test SOURCES apps/plan_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI)
sfrida_add_test(capture_cli_test SOURCES apps/capture_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::core ZLIB::ZLIB RUNS_CLI)
sfrida_add_test(real_canvas_cli_test SOURCES apps/real_canvas_cli_test.cpp apps/cli_test_util.cpp apps/sweep_test_util.cpp
  LIBS sfrida::capture sfrida::stroke RUNS_CLI)
sfrida_add_test(plan_e2e_test SOURCES apps/plan_e2e_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI)
sfrida_add_test(check_cli_test SOURCES apps/check_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI)
sfrida_add_test(config_cli_test SOURCES apps/config_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp LIBS sfrida::core RUNS_CLI)
# The run's checkpoint writer thread (apps/paint), compiled in: the CLI tests cover its use.
sfrida_add_test(checkpoint_writer_test SOURCES apps/checkpoint_writer_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/paint/checkpoint_writer.cpp LIBS sfrida::core)
target_include_directories(checkpoint_writer_test PRIVATE ${PROJECT_SOURCE_DIR}/apps)
sfrida_add_test(options_cli_test SOURCES apps/options_cli_test.cpp apps/cli_test_util.cpp apps/run_folder_util.cpp apps/plan_fixture.cpp LIBS sfrida::stroke RUNS_CLI)
# `cmake --install` into a fresh prefix, then the installed program (docs/cli.md#install).
sfrida_add_test(install_cli_test SOURCES apps/install_cli_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI
  LABELS install)
target_compile_definitions(install_cli_test PRIVATE SFRIDA_CMAKE="${CMAKE_COMMAND}" SFRIDA_BUILD_DIR="${PROJECT_BINARY_DIR}")
# The CMake package: install, then a consumer project (tests/package/consumer)
# built with find_package(sfrida) runs (docs/architecture.md#using-sfrida-from-cmake).
sfrida_add_test(package_test SOURCES package/package_test.cpp apps/cli_test_util.cpp LIBS sfrida::core RUNS_CLI
  LABELS install)
target_compile_definitions(package_test PRIVATE SFRIDA_CMAKE="${CMAKE_COMMAND}" SFRIDA_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SFRIDA_CMAKE_GENERATOR="${CMAKE_GENERATOR}" SFRIDA_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  SFRIDA_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER}" SFRIDA_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  SFRIDA_WITH_TORCH_BUILT=$<BOOL:${SFRIDA_WITH_TORCH}>)
# README.md's CI step, as examples/ci_check.sh runs it: a small paint on the twin, then sfrida check.
add_test(NAME readme_ci_example_test COMMAND bash ${PROJECT_SOURCE_DIR}/examples/ci_check.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set(readme_ci_env "SFRIDA=$<TARGET_FILE:sfrida>;OUT=${CMAKE_CURRENT_BINARY_DIR}/readme_ci_example")
if(SFRIDA_SANITIZE)
  list(APPEND readme_ci_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.txt")
endif()
set_tests_properties(readme_ci_example_test PROPERTIES TIMEOUT 600 LABELS twin ENVIRONMENT "${readme_ci_env}")
sfrida_add_test(trajectory_cli_test SOURCES apps/trajectory_cli_test.cpp apps/cli_test_util.cpp apps/plan_fixture.cpp LIBS sfrida::motion
  LABELS trajectory RUNS_CLI)
# report: the pictures and the page (tests/report/), and the page in a real browser
sfrida_add_test(report_test SOURCES report/report_test.cpp LIBS sfrida::report)
sfrida_add_test(report_browser_test SOURCES apps/report_browser_test.cpp apps/cli_test_util.cpp LIBS sfrida::core LABELS twin RUNS_CLI)

# A real single-node Slurm cluster for sweep_slurm_test: the fixture starts it
# before the suite and stops it after (docs/calibration.md#a-single-node-cluster).
# If it cannot start, the setup test fails and so does the suite (never skipped).
# The folder is under /tmp (munged needs a socket folder every user can reach),
# named after the build folder so that two build trees do not share a cluster.
string(MD5 slurm_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${slurm_hash}" 0 10 slurm_hash)
set(SFRIDA_SLURM_DIR "/tmp/sfrida-slurm-${slurm_hash}")
add_test(NAME slurm_cluster_start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm_local.sh start ${SFRIDA_SLURM_DIR})
add_test(NAME slurm_cluster_stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm_local.sh stop ${SFRIDA_SLURM_DIR})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster TIMEOUT 120 LABELS slurm)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60 LABELS slurm)
sfrida_add_test(sweep_slurm_test SOURCES apps/sweep_slurm_test.cpp apps/cli_test_util.cpp apps/sweep_test_util.cpp
  LIBS sfrida::stroke TIMEOUT 300 LABELS slurm RUNS_CLI)
set_tests_properties(sweep_slurm_test PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster)
set_property(TEST sweep_slurm_test APPEND PROPERTY ENVIRONMENT "SLURM_CONF=${SFRIDA_SLURM_DIR}/slurm.conf")

if(SFRIDA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# TorchScript plug-ins: tiny seeded models scripted at build time with
# Debian's python3-torch (tests/planner/torch_guidance/make_models.py).
if(SFRIDA_WITH_TORCH)
  set(torch_models_dir ${CMAKE_CURRENT_BINARY_DIR}/torch_models)
  add_custom_command(OUTPUT ${torch_models_dir}/image_encoder.pt
    COMMAND ${SFRIDA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/planner/torch_guidance/make_models.py ${torch_models_dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planner/torch_guidance/make_models.py
    COMMENT "Scripting the tiny TorchScript test models")
  add_custom_target(sfrida_torch_test_models DEPENDS ${torch_models_dir}/image_encoder.pt)
  sfrida_add_test(torch_plugins_test SOURCES planner/torch_guidance/torch_plugins_test.cpp
    LIBS sfrida::torch sfrida::optimize LABELS torch)
  add_dependencies(torch_plugins_test sfrida_torch_test_models)
  target_compile_definitions(torch_plugins_test PRIVATE SFRIDA_TORCH_MODELS="${torch_models_dir}")
  # The program opens the plug-in module only when a model is given.
  sfrida_add_test(torch_plugin_cli_test SOURCES apps/torch_plugin_cli_test.cpp apps/cli_test_util.cpp
    LIBS sfrida::core LABELS torch RUNS_CLI)
  add_dependencies(torch_plugin_cli_test sfrida_torch_test_models)
  target_compile_definitions(torch_plugin_cli_test PRIVATE SFRIDA_TORCH_MODELS="${torch_models_dir}")
  target_compile_definitions(install_cli_test PRIVATE SFRIDA_TORCH_MODELS="${torch_models_dir}")
  add_dependencies(install_cli_test sfrida_torch_test_models)
endif()

# The Python module under Debian's python3-pytest.
if(SFRIDA_WITH_PYTHON)
  add_test(NAME python_module_test
    COMMAND ${SFRIDA_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module_test PROPERTIES TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:sfrida_python>;SFRIDA_EXE=$<TARGET_FILE:sfrida>;SFRIDA_SOURCE_DIR=${PROJECT_SOURCE_DIR};SFRIDA_TORCH_MODELS=$<$<BOOL:${SFRIDA_WITH_TORCH}>:${CMAKE_CURRENT_BINARY_DIR}/torch_models>")
endif()
