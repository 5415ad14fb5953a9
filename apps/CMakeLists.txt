# The sfrida program: main, and one folder per command family. Thin wiring of
# the libraries; process orchestration (sweeps) lives here, not in a library.
# The planner's option handling, shared by the program and the Python module
# (python/), so both read options through the same code.
add_library(sfrida_app_plan OBJECT
  common/cli_common.cpp common/stop_signal.cpp
  plan/guidance_options.cpp plan/plugin_models.cpp plan/plan_setup.cpp)
target_include_directories(sfrida_app_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sfrida_app_plan PUBLIC sfrida::planner sfrida::capture CLI11::CLI11 PRIVATE sfrida_warnings)
if(SFRIDA_WITH_PYTHON)
  set_target_properties(sfrida_app_plan PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
if(SFRIDA_WITH_TORCH)
  target_link_libraries(sfrida_app_plan PUBLIC sfrida::torch)
  target_compile_definitions(sfrida_app_plan PUBLIC SFRIDA_HAS_TORCH)
endif()

add_executable(sfrida
  main.cpp
  common/run_report.cpp
  plan/cmd_plan.cpp plan/cmd_render.cpp
  encode/cmd_encode.cpp
  motion/cmd_kin.cpp motion/cmd_otg.cpp motion/cmd_trajectory.cpp
  paint/twin_run.cpp paint/run_fingerprint.cpp paint/manual_run.cpp paint/cmd_execute.cpp
  calibrate/cmd_calibrate.cpp calibrate/cmd_probe.cpp calibrate/cmd_sweep.cpp
  calibrate/sweep_grid.cpp calibrate/sweep_json.cpp calibrate/sweep_folder.cpp calibrate/sweep_process.cpp
  calibrate/sweep_local.cpp calibrate/sweep_slurm.cpp calibrate/sweep_collect.cpp calibrate/sweep_plot.cpp
  capture/cmd_markers.cpp
)
target_include_directories(sfrida PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sfrida PRIVATE sfrida_app_plan sfrida::sim sfrida::planner sfrida::report CLI11::CLI11 ZLIB::ZLIB sfrida_warnings)
