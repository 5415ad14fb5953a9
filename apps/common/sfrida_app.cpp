// The sfrida program's command line (apps/common/sfrida_app.hpp).
#include "common/sfrida_app.hpp"

#include <string>

#include "common/commands.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::app {

std::unique_ptr<CLI::App> make_sfrida_app() {
  auto made = std::make_unique<CLI::App>(
      "sfrida: a GPU-free digital twin of a sound- and emotion-guided robot painter (S-FRIDA).\n"
      "Plans brush strokes from images, sound, speech, emotion and text, executes them on a\n"
      "MuJoCo-simulated xArm with a compliant brush, renders the run off-screen, and calibrates\n"
      "the planner's stroke model from what the twin painted.\n"
      "Exit status: 0 success, 2 bad input (the message names it), 1 a failure of the run,\n"
      "130/143 stopped by SIGINT/SIGTERM (checkpoint and log written, no temporary left).");
  CLI::App& app = *made;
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
  add_plan_command(app);
  add_render_command(app);
  add_kin_command(app);
  add_otg_command(app);
  add_trajectory_command(app);
  add_execute_command(app);
  add_calibrate_command(app);
  add_sweep_command(app);
  add_encode_command(app);
  add_probe_command(app);
  add_capture_commands(app);
  add_check_command(app);
  for (CLI::App* cmd : app.get_subcommands({}))
    cmd->footer("--config FILE reads these options from a TOML file: name=value lines in the command's\n"
                "section ([" + cmd->get_name() + "], [kin.reach] for a nested one), as a run folder's config.toml\n"
                "holds them; options on the command line win.");
  return made;
}

void check_command_word(const CLI::App& app, const std::string& word) {
  if (word.empty() || word.front() == '-') return;
  std::string names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (command->check_name(word)) return;
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  throw InputError("sfrida", "command = " + word, "unknown command; the commands are " + names);
}

}  // namespace sfrida::app
