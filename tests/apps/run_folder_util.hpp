#pragma once
/// Run folders in the CLI tests: every output with its bytes, the
/// temporaries a run left, report.json without its run-dependent entries,
/// and runs stopped by a real signal at a seeded moment
/// (docs/reliability.md#kill-and-resume).
#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {

/// Every file under `dir`, relative path -> bytes, but those `skip` names:
/// a relative path, or a folder as "name/".
std::map<std::string, std::string> outputs_of(const std::filesystem::path& dir,
                                              const std::vector<std::string>& skip = {"timings.json", "checkpoint/"});

/// What differs between two outputs_of maps ("x missing", "x differs", "x extra"); empty when they are equal.
std::vector<std::string> output_differences(const std::map<std::string, std::string>& expected,
                                            const std::map<std::string, std::string>& got);

/// The `*.tmp-*` files under `dir` (what an interrupted atomic write leaves).
std::vector<std::string> temporaries_in(const std::filesystem::path& dir);

/// The pid of a process that has ended (a temporary named for it is stale).
pid_t dead_pid();

/// DIR/report.json but its video, outputs and provenance entries: a resumed
/// run's video covers only the resumed part, and its command line says --resume.
nlohmann::json report_without_video(const std::filesystem::path& dir);

/// `count` moments spread at random over [0.1, 0.9] x `wall` seconds, drawn from `seed`.
std::vector<double> seeded_moments(unsigned seed, int count, double wall);

/// Runs SFRIDA_EXE with `args` and sends it `signal` `at` seconds after the
/// start (CliResult::signal_sent: it was still running then).
CliResult run_sfrida_signalled_at(const std::vector<std::string>& args, double at, int signal);

/// run_sfrida_signalled_at, for a run that must still be running at `at`:
/// when it ended first (a machine less loaded than when `at` was drawn),
/// `out` is emptied and the run repeated with `at` halved, up to 4 times.
/// `at` receives the moment the signal went out at.
CliResult run_sfrida_signalled_during(const std::vector<std::string>& args, double& at, int signal,
                                      const std::filesystem::path& out);

/// `args` with `more` appended.
std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more);

}  // namespace sfrida::test
