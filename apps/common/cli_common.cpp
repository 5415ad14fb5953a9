#include "common/cli_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace sfrida::app {

std::string format_fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

CLI::Option* add_quiet_flag(CLI::App* cmd, bool& quiet) {
  return cmd->add_flag("--quiet", quiet, "no progress and no summary lines (errors still go to stderr)");
}

CLI::Option* add_json_flag(CLI::App* cmd, bool& json) {
  return cmd->add_flag("--json", json, "print the figures as one JSON document on stdout (nothing else on stdout)");
}

void print_json(const nlohmann::json& doc) {
  std::fputs((doc.dump(2) + "\n").c_str(), stdout);
  std::fflush(stdout);
}

CLI::Option* add_robot_option(CLI::App* cmd, std::string& robot) {
  return cmd->add_option("--robot", robot, "robot model: xarm7 or xarm6")->check(CLI::IsMember(kRobots))
      ->capture_default_str();
}

CLI::Option* add_models_option(CLI::App* cmd, std::string& models) {
  return cmd->add_option("--models", models,
                         "models folder: URDFs, scene.json, brushes/ (default: $SFRIDA_MODELS_DIR, else the installed "
                         "share/sfrida/models, else models/ found from the program)");
}

CLI::Option* add_scene_option(CLI::App* cmd, std::string& scene) {
  return cmd->add_option("--scene", scene, "scene layout file (default: MODELS/scene.json)");
}

namespace {
constexpr std::string_view kDeprecatedPrefix = "deprecated: use ";
}  // namespace

std::string deprecated_alias_description(const std::string& current) { return std::string(kDeprecatedPrefix) + current; }

bool is_deprecated_alias(const CLI::Option& opt, std::string* current) {
  const std::string& d = opt.get_description();
  if (!opt.get_group().empty() || d.rfind(kDeprecatedPrefix, 0) != 0) return false;
  if (current != nullptr) *current = d.substr(kDeprecatedPrefix.size());
  return true;
}

bool progress_wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(std::max(total, 1L)), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_draw_(start_ - std::chrono::seconds(1)) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(long done, std::string_view extra) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const double frac = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  const int fill = static_cast<int>(frac * kWidth);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  std::string bar(static_cast<std::size_t>(fill), '=');
  bar.resize(kWidth, ' ');
  std::fprintf(stderr, "\r%s [%s] %ld/%ld  ETA %.0f s  %.*s\033[K", label_.c_str(), bar.c_str(), done, total_,
               eta, static_cast<int>(extra.size()), extra.data());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\n");
}

}  // namespace sfrida::app
