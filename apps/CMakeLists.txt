# The sfrida program: thin wiring of the libraries into subcommands.
add_executable(sfrida
  main.cpp
  cli_common.cpp
  guidance_options.cpp
  plan_setup.cpp
  cmd_plan.cpp
  cmd_render.cpp
  cmd_kin.cpp
  cmd_otg.cpp
  cmd_trajectory.cpp
  twin_run.cpp
  cmd_execute.cpp
  cmd_calibrate.cpp
  cmd_encode.cpp
)
target_link_libraries(sfrida PRIVATE sfrida::sim sfrida::planner CLI11::CLI11 sfrida_warnings)
