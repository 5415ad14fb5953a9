// sfrida otg --cases IN.csv --out OUT.csv: batch solve of OTG cases.
// IN:  id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax (each field after dofs a
//      space-separated vector of `dofs` numbers).
// OUT: id,duration,status (duration with 17 significant digits; "nan" when the
//      status is not ok). The last stdout line is `mean_solve_us X`: the
//      thread CPU time per solve [us] (the wall-clock mean is the line before);
//      --json prints the same figures as one JSON object, --quiet nothing.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/csv.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/otg/otg.hpp"

namespace sfrida::app {
namespace {

const std::vector<std::string> kHeader{"id", "dofs", "p0", "v0", "a0", "pt", "vt", "vmax", "amax", "jmax"};

// The largest dofs a case may have.
constexpr long long kMaxDofs = 64;

struct Case {
  std::string id;
  sim::OtgInput input;
};

std::vector<Case> read_cases(const std::string& file) {
  const CsvTable table = read_csv(file, kHeader);
  std::vector<Case> cases;
  for (const CsvRow& row : table.rows) {
    if (row.cells[0].empty()) table.fail(row, 0, "empty id");
    const auto n = static_cast<std::size_t>(table.integer(row, 1, 1, kMaxDofs));
    Case c;
    c.id = row.cells[0];
    c.input.current_position = table.numbers(row, 2, n);
    c.input.current_velocity = table.numbers(row, 3, n);
    c.input.current_acceleration = table.numbers(row, 4, n);
    c.input.target_position = table.numbers(row, 5, n);
    c.input.target_velocity = table.numbers(row, 6, n);
    c.input.max_velocity = table.numbers(row, 7, n);
    c.input.max_acceleration = table.numbers(row, 8, n);
    c.input.max_jerk = table.numbers(row, 9, n);
    cases.push_back(std::move(c));
  }
  return cases;
}

double thread_cpu_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

struct OtgCli {
  std::string cases, out;
  bool quiet{false}, json{false};
};

void run(const OtgCli& cli) {
  const std::string& cases_path = cli.cases;
  const std::string& out_path = cli.out;
  const std::vector<Case> cases = read_cases(cases_path);
  std::map<std::size_t, std::unique_ptr<sim::Otg>> generators;
  for (const Case& c : cases) {
    auto& otg = generators[c.input.dofs()];
    if (!otg) otg = std::make_unique<sim::Otg>(c.input.dofs());  // created (and warmed) outside the timed loop
  }
  // The timed loop only solves; formatting comes after. The mean is the
  // thread's CPU time per solve (what a shared machine's load does not inflate);
  // the wall-clock mean is printed too.
  sim::OtgTrajectory trajectory;
  std::vector<sim::OtgResult> results(cases.size());
  std::vector<double> durations(cases.size());
  const double cpu0 = thread_cpu_us();
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    results[i] = generators[cases[i].input.dofs()]->calculate(cases[i].input, trajectory);
    durations[i] = trajectory.duration();
  }
  const double cpu_us = thread_cpu_us() - cpu0;
  const double wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0).count();
  CsvWriter out({"id", "duration", "status"});
  std::size_t ok = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    char buf[64];
    if (results[i] == sim::OtgResult::ok) {
      std::snprintf(buf, sizeof buf, "%.17g", durations[i]);
      ++ok;
    } else {
      std::snprintf(buf, sizeof buf, "nan");
    }
    out.row({cases[i].id, buf, std::string(sim::to_word(results[i]))});
  }
  write_file_atomic(out_path, out.text());
  const double n = cases.empty() ? 1.0 : static_cast<double>(cases.size());
  if (cli.json) {
    print_json({{"cases", cases.size()}, {"ok", ok}, {"mean_solve_wall_us", wall_us / n}, {"mean_solve_us", cpu_us / n}});
  } else if (!cli.quiet) {
    std::printf("cases %zu ok %zu\n", cases.size(), ok);
    std::printf("mean_solve_wall_us %.4f\n", wall_us / n);
    std::printf("mean_solve_us %.4f\n", cpu_us / n);
  }
}

}  // namespace

void add_otg_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("otg", "Batch-solve jerk-limited OTG cases from a CSV file (tests, benchmarks)");
  auto cli = std::make_shared<OtgCli>();
  cmd->add_option("--cases", cli->cases, "input CSV: id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax (vectors space-separated)")
      ->required();
  cmd->add_option("--out", cli->out, "output CSV: id,duration,status")->required();
  add_quiet_flag(cmd, cli->quiet);
  add_json_flag(cmd, cli->json)->excludes("--quiet");
  cmd->callback([cli] { run(*cli); });
}

}  // namespace sfrida::app
