#pragma once
/// Each subcommand of `sfrida` lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>

namespace sfrida::app {

void add_plan_command(CLI::App& app);        // cmd_plan.cpp
void add_render_command(CLI::App& app);      // cmd_render.cpp
void add_kin_command(CLI::App& app);         // cmd_kin.cpp
void add_otg_command(CLI::App& app);         // cmd_otg.cpp
void add_trajectory_command(CLI::App& app);  // cmd_trajectory.cpp
void add_execute_command(CLI::App& app);     // cmd_execute.cpp (execute and paint)
void add_calibrate_command(CLI::App& app);   // calibrate/cmd_calibrate.cpp
void add_sweep_command(CLI::App& app);       // calibrate/cmd_sweep.cpp
void add_encode_command(CLI::App& app);      // cmd_encode.cpp
void add_probe_command(CLI::App& app);       // calibrate/cmd_probe.cpp
void add_capture_commands(CLI::App& app);    // capture/cmd_markers.cpp (markers and register)
void add_check_command(CLI::App& app);       // check/cmd_check.cpp

}  // namespace sfrida::app
