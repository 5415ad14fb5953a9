// `sfrida check REPORT --min KEY=VALUE --max KEY=VALUE ... [--junit FILE]`:
// bounds on a run's report.json for a CI step (README.md#checking-a-run-in-ci).
// Exit 0 when every bound holds, 1 when one fails (each failed bound named
// with its measured value), 2 on bad input (report, key, bound).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "check/junit_xml.hpp"
#include "check/report_bounds.hpp"
#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::app {
namespace {

struct CheckCli {
  std::string report, junit;
  std::vector<std::string> mins, maxes;
  bool quiet{false};
};

void run_check(const CheckCli& c) {
  std::vector<ReportBound> bounds;
  for (const auto& t : c.mins) bounds.push_back(parse_report_bound(t, ReportBound::Kind::min));
  for (const auto& t : c.maxes) bounds.push_back(parse_report_bound(t, ReportBound::Kind::max));
  if (bounds.empty()) throw InputError("sfrida check", "--min/--max", "give at least one bound");
  const nlohmann::json report = read_json_input(c.report, [&] { return parse_json_file(c.report); });
  if (!report.is_object()) throw InputError(c.report, "", "must be a JSON object (a report.json)");
  const std::vector<BoundOutcome> outcomes = check_report_bounds(report, c.report, bounds);
  if (!c.junit.empty()) write_file_atomic(c.junit, junit_xml(c.report, outcomes));
  std::string failed;
  std::size_t failures = 0;
  for (const auto& o : outcomes) {
    if (!c.quiet) std::cout << (o.passed ? "pass " : "FAIL ") << outcome_text(o) << "\n";
    if (o.passed) continue;
    ++failures;
    failed += (failed.empty() ? "" : "; ") + outcome_text(o);
  }
  std::cout.flush();
  if (failures > 0)
    throw RuntimeFailure(std::to_string(failures) + " of " + std::to_string(outcomes.size()) + " bounds failed on " +
                         c.report + ": " + failed);
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto c = std::make_shared<CheckCli>();
  auto* cmd = app.add_subcommand(
      "check",
      "Check bounds on the numbers of a run's report.json, for CI: exit 0 when every bound holds,\n"
      "1 when one fails (each failed bound named with its measured value), 2 on bad input.\n"
      "KEY is a dotted path into the report (a segment of digits indexes an array).\n"
      "Example: sfrida check runs/x/report.json --min metrics.planned_vs_canvas.ssim=0.7 \\\n"
      "           --max tracking_error_rad.max=0.01 --junit check.xml");
  cmd->add_option("report", c->report, "report.json of a run (plan, execute, paint, calibrate)")->required();
  cmd->add_option("--min", c->mins, "KEY=VALUE: the number at KEY must be >= VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--max", c->maxes, "KEY=VALUE: the number at KEY must be <= VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--junit", c->junit, "also write the outcome as a JUnit XML file (one testcase per bound)");
  cmd->add_flag("--quiet", c->quiet, "no line per bound on stdout (a failure still names each failed bound)");
  cmd->callback([c] { run_check(*c); });
}

}  // namespace sfrida::app
