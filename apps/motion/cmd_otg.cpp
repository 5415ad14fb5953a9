// sfrida otg --cases IN.csv --out OUT.csv: batch solve of OTG cases.
// IN:  id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax (each field after dofs a
//      space-separated vector of `dofs` numbers).
// OUT: id,duration,status (duration with 17 significant digits; "nan" when the
//      status is not ok). The last stdout line is `mean_solve_us X`: the
//      thread CPU time per solve [us] (the wall-clock mean is the line before).
#include <time.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/otg/otg.hpp"

namespace sfrida::app {
namespace {

constexpr const char* kHeader = "id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax";

struct Case {
  std::string id;
  OtgInput input;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

/// Parses one space-separated vector of exactly n numbers.
std::vector<double> parse_vector(const std::string& text, std::size_t n, const std::string& file,
                                 const std::string& where, const char* field) {
  std::vector<double> out;
  std::istringstream ss(text);
  std::string tok;
  while (ss >> tok) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size())
      throw InputError(file, where, std::string("field ") + field + ": '" + tok + "' is not a number");
    out.push_back(x);
  }
  if (out.size() != n)
    throw InputError(file, where,
                     std::string("field ") + field + " has " + std::to_string(out.size()) + " numbers, dofs says " +
                         std::to_string(n));
  return out;
}

std::vector<Case> read_cases(const std::string& file) {
  const std::string text = read_file(file);
  std::vector<Case> cases;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "line " + std::to_string(line_no);
    if (!header) {
      if (line != kHeader) throw InputError(file, where, std::string("header must be '") + kHeader + "'");
      header = true;
      continue;
    }
    if (line.empty()) continue;
    const auto f = split(line, ',');
    if (f.size() != 10)
      throw InputError(file, where, "expected 10 comma-separated fields, found " + std::to_string(f.size()));
    if (f[0].empty()) throw InputError(file, where, "empty id");
    std::size_t used = 0;
    long dofs = 0;
    try {
      dofs = std::stol(f[1], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != f[1].size() || dofs < 1 || dofs > 64)
      throw InputError(file, where, "dofs = '" + f[1] + "': must be an integer in [1, 64]");
    const auto n = static_cast<std::size_t>(dofs);
    Case c;
    c.id = f[0];
    c.input.current_position = parse_vector(f[2], n, file, where, "p0");
    c.input.current_velocity = parse_vector(f[3], n, file, where, "v0");
    c.input.current_acceleration = parse_vector(f[4], n, file, where, "a0");
    c.input.target_position = parse_vector(f[5], n, file, where, "pt");
    c.input.target_velocity = parse_vector(f[6], n, file, where, "vt");
    c.input.max_velocity = parse_vector(f[7], n, file, where, "vmax");
    c.input.max_acceleration = parse_vector(f[8], n, file, where, "amax");
    c.input.max_jerk = parse_vector(f[9], n, file, where, "jmax");
    cases.push_back(std::move(c));
  }
  if (!header) throw InputError(file, "line 1", std::string("missing header '") + kHeader + "'");
  return cases;
}

double thread_cpu_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void run(const std::string& cases_path, const std::string& out_path) {
  const std::vector<Case> cases = read_cases(cases_path);
  std::map<std::size_t, std::unique_ptr<Otg>> generators;
  for (const Case& c : cases) {
    auto& otg = generators[c.input.dofs()];
    if (!otg) otg = std::make_unique<Otg>(c.input.dofs());  // created (and warmed) outside the timed loop
  }
  // The timed loop only solves; formatting comes after. The mean is the
  // thread's CPU time per solve (what a shared machine's load does not inflate);
  // the wall-clock mean is printed too.
  OtgTrajectory trajectory;
  std::vector<OtgResult> results(cases.size());
  std::vector<double> durations(cases.size());
  const double cpu0 = thread_cpu_us();
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    results[i] = generators[cases[i].input.dofs()]->calculate(cases[i].input, trajectory);
    durations[i] = trajectory.duration();
  }
  const double cpu_us = thread_cpu_us() - cpu0;
  const double wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0).count();
  std::string out = "id,duration,status\n";
  std::size_t ok = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    char buf[64];
    if (results[i] == OtgResult::ok) {
      std::snprintf(buf, sizeof buf, "%.17g", durations[i]);
      ++ok;
    } else {
      std::snprintf(buf, sizeof buf, "nan");
    }
    out += cases[i].id + "," + buf + "," + std::string(to_word(results[i])) + "\n";
  }
  write_file_atomic(out_path, out);
  const double n = cases.empty() ? 1.0 : static_cast<double>(cases.size());
  std::printf("cases %zu ok %zu\n", cases.size(), ok);
  std::printf("mean_solve_wall_us %.4f\n", wall_us / n);
  std::printf("mean_solve_us %.4f\n", cpu_us / n);
}

}  // namespace

void add_otg_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("otg", "Batch-solve jerk-limited OTG cases from a CSV file (tests, benchmarks)");
  auto cases = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--cases", *cases, "input CSV: id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax (vectors space-separated)")
      ->required();
  cmd->add_option("--out", *out, "output CSV: id,duration,status")->required();
  cmd->callback([cases, out] { run(*cases, *out); });
}

}  // namespace sfrida::app
