// Provenance of a run and its config.toml (apps/common/provenance.hpp,
// docs/reliability.md#provenance).
#include "common/provenance.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <iterator>
#include <set>

#include "common/build_info.hpp"
#include "common/cli_common.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

// argv as the kernel holds it (NUL-separated): the command line exactly as
// given, without a copy kept in a global by main().
std::vector<std::string> process_argv() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> argv;
  std::string arg;
  for (const char c : bytes) {
    if (c == '\0') {
      argv.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  if (!arg.empty()) argv.push_back(arg);
  return argv;
}

// "plan", or "kin.reach" for a nested command: the TOML section CLI11 routes to it.
std::string command_path(const CLI::App& cmd) {
  std::string path = cmd.get_name();
  for (const CLI::App* p = cmd.get_parent(); p != nullptr && p->get_parent() != nullptr; p = p->get_parent())
    path = p->get_name() + "." + path;
  return path;
}

bool excluded_by_a_given_option(const CLI::Option& opt) {
  for (const CLI::Option* other : opt.get_excludes())
    if (other->count() > 0) return true;
  return false;
}

// Options whose values are outputs or folders written, never inputs to hash.
bool names_an_output(const std::string& option) { return option == "out" || option == "write-set" || option == "junit"; }

// The deprecated alias of `opt` (e.g. --iterations of --iters) when it was
// given: its value is recorded under the current name.
const CLI::Option* given_alias_of(const CLI::App& cmd, const CLI::Option& opt) {
  std::string current;
  for (const CLI::Option* other : cmd.get_options())
    if (other->count() > 0 && is_deprecated_alias(*other, &current) && current == opt.get_name()) return other;
  return nullptr;
}

}  // namespace

std::vector<EffectiveOption> effective_options(const CLI::App& cmd) {
  std::vector<EffectiveOption> out;
  for (const CLI::Option* option : cmd.get_options()) {
    if (!option->get_configurable()) continue;  // --help (and --config, which main holds)
    if (is_deprecated_alias(*option)) continue;  // recorded under the name it stands for
    const CLI::Option* alias = given_alias_of(cmd, *option);
    const CLI::Option* source = alias != nullptr ? alias : option;
    EffectiveOption e;
    e.name = option->get_single_name();
    e.flag = source->get_expected_min() == 0;
    e.given = source->count() > 0;
    if (e.given && e.flag) {
      // A flag's results are "true", "-1" (a config's false) etc.: one spelling, so a config
      // read back writes the same config.toml.
      e.values = {source->as<bool>() ? "true" : "false"};
    } else if (e.given) {
      e.values = source->reduced_results();
    } else {
      const std::string d = source->get_default_str();
      if (d.empty() || d == "[]" || excluded_by_a_given_option(*option)) continue;
      e.values = {d};
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string config_toml(const CLI::App& cmd) {
  const std::string section = command_path(cmd);
  std::string text = "# sfrida " + std::string(SFRIDA_VERSION) + ": the effective options of this `sfrida " +
                     section + "` run (given and default).\n# Rerun it: sfrida " + section +
                     " --config config.toml [--out OTHER]; options given on the command line win.\n";
  text += "[" + section + "]\n";
  for (const auto& e : effective_options(cmd)) text += e.name + "=" + CLI::detail::ini_join(e.values) + "\n";
  return text;
}

nlohmann::json run_provenance(const CLI::App& cmd, const std::vector<fs::path>& read_files) {
  nlohmann::json options = nlohmann::json::object();
  auto inputs = nlohmann::json::array();
  std::set<std::string> hashed;
  auto add_input = [&](const std::string& path, const std::string& from) {
    std::error_code ec;
    if (path.empty() || !fs::is_regular_file(path, ec) || !hashed.insert(path).second) return;
    inputs.push_back({{"path", path}, {"from", from}, {"sha256", sha256_of_file(path)}});
  };
  for (const auto& e : effective_options(cmd)) {
    if (e.flag) options[e.name] = e.values.size() == 1 && e.values[0] == "true";
    else if (e.values.size() == 1) options[e.name] = e.values[0];
    else options[e.name] = e.values;
    if (e.flag || names_an_output(e.name)) continue;
    for (const auto& v : e.values) add_input(v, "--" + e.name);
  }
  for (const auto& f : read_files) add_input(f.string(), "models");
  return {{"program", "sfrida"},
          {"version", SFRIDA_VERSION},
          {"git_commit", std::string(build_git_commit())},
          {"git_tree", std::string(build_git_tree())},
          {"command", command_path(cmd)},
          {"argv", process_argv()},
          {"options", options},
          {"inputs", inputs}};
}

void write_run_config(const fs::path& dir, const CLI::App& cmd) { write_file_atomic(dir / "config.toml", config_toml(cmd)); }

std::string sha256_of_file(const fs::path& path) {
  const std::string bytes = read_file(path);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr) != 1)
    throw RuntimeFailure("sha256 of " + path.string() + " failed (OpenSSL)");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

}  // namespace sfrida::app
