#pragma once
/// Helpers shared by the subcommands: progress on a terminal, option checks.
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sfrida/core/error.hpp"

namespace sfrida::app {

/// Runs `read` (a reader of the JSON file `file`) and turns every JSON library
/// error it lets through (nlohmann reports some malformed numbers such as
/// 1e999 as out_of_range, not parse_error) into an InputError naming the file.
template <class Read>
auto read_json_input(const std::string& file, Read&& read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("not valid JSON (") + e.what() + ")");
  }
}

/// The options every command spells the same way (docs/cli.md#one-name-per-idea).

/// --quiet: no progress, no summary lines (errors still go to stderr).
CLI::Option* add_quiet_flag(CLI::App* cmd, bool& quiet);

/// --json: the command's figures as one JSON document on stdout, nothing else on stdout.
CLI::Option* add_json_flag(CLI::App* cmd, bool& json);

/// Prints `doc` (one JSON document and a newline) on stdout.
void print_json(const nlohmann::json& doc);

/// The robots the models folder holds (xarm7, xarm6).
inline const std::vector<std::string> kRobots{"xarm7", "xarm6"};

/// --robot NAME, checked at parse time against kRobots (CLI11 names the
/// option and the value; exit 2), the same way on every command.
CLI::Option* add_robot_option(CLI::App* cmd, std::string& robot);

/// --models DIR: the models folder (default: found from the program).
CLI::Option* add_models_option(CLI::App* cmd, std::string& models);

/// --scene FILE: the scene layout (default: MODELS/scene.json).
CLI::Option* add_scene_option(CLI::App* cmd, std::string& scene);

/// The description of a deprecated alias of `--current`: hidden from --help,
/// never written to config.toml (its value is recorded under `--current`).
std::string deprecated_alias_description(const std::string& current);

/// True when `opt` is a deprecated alias; `current` receives the option it stands for.
bool is_deprecated_alias(const CLI::Option& opt, std::string* current = nullptr);

/// Adds `old_name` (e.g. "--iterations") as a hidden alias of `current`,
/// bound to the same variable, so old scripts and config.toml files keep
/// working; giving both is an error (exit 2). Not CLI11's excludes(), which
/// would name the hidden alias in --help.
template <class T>
CLI::Option* add_deprecated_alias(CLI::App* cmd, const std::string& old_name, CLI::Option* current, T& variable) {
  CLI::Option* alias = cmd->add_option(old_name, variable, deprecated_alias_description(current->get_name()));
  alias->group("")->default_str("")->check(CLI::Validator(
      [current](const std::string&) {
        return current->count() > 0 ? "is the old name of " + current->get_name() + ": give only one of them"
                                    : std::string();
      },
      "", "alias of " + current->get_name()));
  return alias;
}

/// `value` with `decimals` digits after the point, for summary lines.
std::string format_fixed(double value, int decimals);

/// True when progress should be drawn: stderr is a terminal and not --quiet.
bool progress_wanted(bool quiet);

/// A one-line progress bar on stderr: `label [=====     ] k/N  ETA 12 s  extra`.
/// Draws nothing when disabled; redraws at most 10 times a second.
class ProgressBar {
 public:
  ProgressBar(std::string label, long total, bool enabled);
  ~ProgressBar();
  void update(long done, std::string_view extra = {});
  void finish();

 private:
  std::string label_;
  long total_;
  bool enabled_;
  bool finished_{false};
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace sfrida::app
