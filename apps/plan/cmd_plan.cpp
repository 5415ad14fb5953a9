// `sfrida plan`: plans a painting (FRIDA's optimizer) from a target image
// and/or guidance inputs; writes DIR/plan.json, DIR/planned.png, DIR/report.json.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "common/provenance.hpp"
#include "common/run_report.hpp"
#include "common/stop_signal.hpp"
#include "plan/plan_setup.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void run_plan(const PlanCli& cli, const std::string& out_dir, bool quiet, const CLI::App& cmd) {
  install_stop_handlers();
  const auto t_start = Clock::now();
  if (out_dir.empty()) throw InputError("sfrida plan", "--out = \"\"", "must name an output folder");
  const PlanSetup setup = prepare_plan(cli, "plan");
  const nlohmann::json provenance = run_provenance(cmd);
  // Only now, with every input read and checked, the output folder.
  const fs::path out = out_dir;
  ensure_output_dir(out);
  const auto t_opt = Clock::now();
  const planner::PlanResult result = run_planner(setup, quiet);
  const double t_optimize = seconds_since(t_opt);
  const auto t_write = Clock::now();
  write_plan_files(out, result);
  nlohmann::json report = plan_report(cli, setup, result);
  report["outputs"] = {{"plan", "plan.json"},         {"planned", "planned.png"}, {"report", "report.json"},
                       {"timings", "timings.json"},   {"html", "report.html"},    {"config", "config.toml"}};
  report["provenance"] = provenance;
  const int iters = setup.options.iterations;
  write_json_atomic(out / "report.json", report);
  write_run_config(out, cmd);
  RunReportContent page{"sfrida plan", setup.target, result.planned, std::nullopt, &setup.guidance, {}, "Plots"};
  write_run_report(out, report, page);
  // Wall times differ run to run: apart from report.json (docs/reliability.md#determinism).
  write_json_atomic(out / "timings.json", {{"format", "sfrida.timings"},
                                           {"version", 1},
                                           {"command", "plan"},
                                           {"read_inputs_s", setup.read_seconds},
                                           {"optimize_s", t_optimize},
                                           {"per_iteration_s", iters > 0 ? t_optimize / iters : 0.0},
                                           {"write_outputs_s", seconds_since(t_write)},
                                           {"total_s", seconds_since(t_start)}});
  if (!quiet)
    std::cout << "plan: " << result.plan.strokes.size() << " strokes, " << result.plan.palette.size()
              << " colors, loss " << format_number(result.curve.front().total) << " -> "
              << format_number(result.curve.back().total) << "; wrote " << (out / "plan.json").string() << ", "
              << (out / "planned.png").string() << ", " << (out / "report.json").string() << "\n";
}

struct PlanCommandCli {
  std::string out;
  bool quiet{false};
};

}  // namespace

void add_plan_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plan",
      "Plan a painting: optimize brush strokes (FRIDA's planner: RMSprop through the differentiable\n"
      "stroke model, shuffled grid start, k-means palette snapped by CIEDE2000) so the painting\n"
      "matches a target image and/or guidance inputs. Writes DIR/plan.json, DIR/planned.png and\n"
      "DIR/report.json. Example: sfrida plan --target assets/targets/sunset.png --out runs/sunset");
  auto own = std::make_shared<PlanCommandCli>();
  cmd->add_option("--out", own->out, "output folder (created)")->required();
  auto cli = add_plan_options(cmd);
  cmd->add_flag("--quiet", own->quiet, "no progress bar and no summary line");
  cmd->callback([cli, own, cmd] { run_plan(*cli, own->out, own->quiet, *cmd); });
}

}  // namespace sfrida::app
