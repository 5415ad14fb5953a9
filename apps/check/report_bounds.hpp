#pragma once
/// Bounds on the numbers of a report.json, as `sfrida check` tests them
/// (README.md#checking-a-run-in-ci): `--min KEY=VALUE`, `--max KEY=VALUE`,
/// KEY a dotted path such as metrics.planned_vs_canvas.ssim (a segment of
/// digits indexes an array).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace sfrida::app {

struct ReportBound {
  enum class Kind { min, max };
  Kind kind{Kind::min};
  std::string key;  ///< dotted path into the report
  double limit{};
  std::string text;  ///< as given, e.g. "metrics.x.ssim=0.7"
};

/// Parses "KEY=VALUE" (VALUE a finite number). Throws InputError naming the
/// option (`--min` or `--max`) and the text when it is malformed.
ReportBound parse_report_bound(std::string_view text, ReportBound::Kind kind);

/// The number at `key` in `report`. Throws InputError naming `report_file`
/// and the key when a segment does not exist (listing what exists there) or
/// the value is not a number.
double report_number(const nlohmann::json& report, const std::string& report_file, const std::string& key);

struct BoundOutcome {
  ReportBound bound;
  double measured{};
  bool passed{};
};

/// Every bound against the report, in the order given.
std::vector<BoundOutcome> check_report_bounds(const nlohmann::json& report, const std::string& report_file,
                                              std::span<const ReportBound> bounds);

/// "metrics.x.ssim >= 0.7" (what is required).
std::string requirement_text(const ReportBound& bound);
/// "metrics.x.ssim = 0.64, below the min 0.7" or "... = 0.83 (min 0.7)".
std::string outcome_text(const BoundOutcome& outcome);

}  // namespace sfrida::app
