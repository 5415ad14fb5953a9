// Bounds on report.json numbers (apps/check/report_bounds.hpp).
#include "check/report_bounds.hpp"

#include <charconv>
#include <cmath>

#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

std::string option_of(ReportBound::Kind kind) { return kind == ReportBound::Kind::min ? "--min" : "--max"; }

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// An array index: digits, few enough for stoull (a longer one indexes nothing anyway).
bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// What exists at a node, for the message when a key is missing.
std::string members_of(const nlohmann::json& node) {
  if (node.is_array()) return "an array of " + std::to_string(node.size()) + " entries";
  if (!node.is_object()) return std::string("a ") + node.type_name() + ", not an object";
  if (node.empty()) return "an empty object";
  constexpr std::size_t kShown = 12;  // enough to spot a typo, short enough for one line
  std::string keys;
  std::size_t n = 0;
  for (const auto& [name, value] : node.items()) {
    if (n++ == kShown) {
      keys += ", ...";
      break;
    }
    keys += (keys.empty() ? "" : ", ") + name;
  }
  return "keys " + keys;
}

}  // namespace

ReportBound parse_report_bound(std::string_view text, ReportBound::Kind kind) {
  const std::string option = option_of(kind);
  const std::string given(text);
  const std::size_t eq = given.rfind('=');
  if (eq == std::string::npos)
    throw InputError("sfrida check", option + " = " + given, "must be KEY=VALUE, e.g. metrics.planned_vs_canvas.ssim=0.7");
  ReportBound b;
  b.kind = kind;
  b.key = given.substr(0, eq);
  b.text = given;
  for (const auto& part : split_key(b.key))
    if (part.empty())
      throw InputError("sfrida check", option + " = " + given, "KEY must be a dotted path without empty parts");
  const std::string value = given.substr(eq + 1);
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, b.limit);
  if (value.empty() || ec != std::errc() || ptr != end || !std::isfinite(b.limit))
    throw InputError("sfrida check", option + " = " + given, "VALUE \"" + value + "\" must be a finite number");
  return b;
}

double report_number(const nlohmann::json& report, const std::string& report_file, const std::string& key) {
  const nlohmann::json* node = &report;
  std::string path;
  for (const auto& part : split_key(key)) {
    const std::string parent = path.empty() ? "the top level" : path;
    path += (path.empty() ? "" : ".") + part;
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && all_digits(part) && std::stoull(part) < node->size()) {
      node = &(*node)[std::stoull(part)];
    } else {
      throw InputError(report_file, key, "no " + path + " in the report (" + parent + " has " + members_of(*node) + ")");
    }
  }
  if (!node->is_number())
    throw InputError(report_file, key, std::string("is ") + node->type_name() + ", not a number");
  return node->get<double>();
}

std::vector<BoundOutcome> check_report_bounds(const nlohmann::json& report, const std::string& report_file,
                                              std::span<const ReportBound> bounds) {
  std::vector<BoundOutcome> out;
  for (const auto& b : bounds) {
    const double v = report_number(report, report_file, b.key);
    const bool ok = b.kind == ReportBound::Kind::min ? v >= b.limit : v <= b.limit;
    out.push_back({b, v, ok});
  }
  return out;
}

std::string requirement_text(const ReportBound& bound) {
  return bound.key + (bound.kind == ReportBound::Kind::min ? " >= " : " <= ") + format_number(bound.limit);
}

std::string outcome_text(const BoundOutcome& o) {
  const bool min = o.bound.kind == ReportBound::Kind::min;
  const std::string measured = o.bound.key + " = " + format_number(o.measured);
  if (o.passed) return measured + (min ? " (min " : " (max ") + format_number(o.bound.limit) + ")";
  return measured + (min ? ", below the min " : ", above the max ") + format_number(o.bound.limit);
}

}  // namespace sfrida::app
