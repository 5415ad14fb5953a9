// sfrida: the command-line program. It only wires the libraries together;
// every error of input is caught here, once, and ends with exit status 2.
#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/commands.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "sfrida: a GPU-free digital twin of a sound- and emotion-guided robot painter (S-FRIDA).\n"
      "Plans brush strokes from images, sound, speech, emotion and text, executes them on a\n"
      "MuJoCo-simulated xArm with a compliant brush, renders the run off-screen, and calibrates\n"
      "the planner's stroke model from what the twin painted.\n"
      "Exit status: 0 success, 2 bad input (the message names it), 1 a failure of the run,\n"
      "130/143 stopped by SIGINT/SIGTERM (checkpoint and log written, no temporary left)."};
  app.set_version_flag("--version", std::string("sfrida ") + SFRIDA_VERSION);
  app.require_subcommand(1);
  // --config FILE (CLI11's TOML) on every command; a run folder's config.toml
  // holds its command's section (docs/reliability.md#provenance). Set before
  // the commands are added, which inherit them: every option keeps its default
  // text (config.toml and the report's effective options), `sfrida plan
  // --config F` reaches the program's --config, and an unknown key is an error.
  app.option_defaults()->always_capture_default();
  app.fallthrough();
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", "",
                 "read options from a TOML file, e.g. a run folder's config.toml ([plan] etc. sections; "
                 "options on the command line win); works before or after the command")
      ->type_name("FILE");
  sfrida::app::add_plan_command(app);
  sfrida::app::add_render_command(app);
  sfrida::app::add_kin_command(app);
  sfrida::app::add_otg_command(app);
  sfrida::app::add_trajectory_command(app);
  sfrida::app::add_execute_command(app);
  sfrida::app::add_calibrate_command(app);
  sfrida::app::add_sweep_command(app);
  sfrida::app::add_encode_command(app);
  sfrida::app::add_probe_command(app);
  sfrida::app::add_capture_commands(app);
  sfrida::app::add_check_command(app);
  for (CLI::App* cmd : app.get_subcommands({}))
    cmd->footer("--config FILE reads these options from a TOML file: name=value lines in the command's\n"
                "section ([" + cmd->get_name() + "], [kin.reach] for a nested one), as a run folder's config.toml\n"
                "holds them; options on the command line win.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const sfrida::InputError& e) {
    std::cerr << "sfrida: error: " << e.what() << "\n";
    return 2;
  } catch (const sfrida::app::Interrupted& e) {
    std::cerr << "sfrida: " << e.what() << "\n";
    return e.exit_status();
  } catch (const sfrida::RuntimeFailure& e) {
    std::cerr << "sfrida: failure: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sfrida: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
