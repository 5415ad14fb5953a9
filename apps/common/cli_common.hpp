#pragma once
/// Helpers shared by the subcommands: progress on a terminal, option checks.
#include <chrono>
#include <string>
#include <string_view>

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
