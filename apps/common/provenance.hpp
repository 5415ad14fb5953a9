#pragma once
/// Where a run came from, recorded in its report (docs/reliability.md#provenance):
/// argv as given, the command's effective options, the program version, the
/// git commit it was built from, and the sha256 of every input file; and the
/// run folder's config.toml, which `--config` reads back to reproduce the run.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace sfrida::app {

/// One option of a command as it took effect.
struct EffectiveOption {
  std::string name;                 ///< long name without dashes, e.g. "strokes"
  std::vector<std::string> values;  ///< as CLI11 holds them (given) or the default
  bool flag{false};                 ///< takes no value
  bool given{false};                ///< on the command line or from --config
};

/// Every configurable option of `cmd` that has a value: the given ones and
/// those with a default (unless an option that excludes it was given).
std::vector<EffectiveOption> effective_options(const CLI::App& cmd);

/// config.toml: a comment, "[command]" and one `name=value` line per
/// effective option, in the TOML subset CLI11 reads.
std::string config_toml(const CLI::App& cmd);

/// The provenance object of a report. `read_files` are files the command
/// reads that no option names (the robot's URDF, the scene, the brush spec);
/// files that options name are found from the option values. Call it before
/// writing outputs (an output may overwrite an input).
nlohmann::json run_provenance(const CLI::App& cmd, const std::vector<std::filesystem::path>& read_files = {});

/// Writes DIR/config.toml (atomically).
void write_run_config(const std::filesystem::path& dir, const CLI::App& cmd);

/// The sha256 of a file's bytes as 64 lower-case hex digits; InputError when unreadable.
std::string sha256_of_file(const std::filesystem::path& path);

}  // namespace sfrida::app
