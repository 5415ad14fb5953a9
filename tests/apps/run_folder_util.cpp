#include "apps/run_folder_util.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <random>

namespace sfrida::test {

namespace fs = std::filesystem;

std::map<std::string, std::string> outputs_of(const fs::path& dir, const std::vector<std::string>& skip) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    bool skipped = false;
    for (const auto& s : skip) skipped = skipped || rel == s || (s.ends_with('/') && rel.starts_with(s));
    if (!skipped) files[rel] = slurp(e.path());
  }
  return files;
}

std::vector<std::string> output_differences(const std::map<std::string, std::string>& expected,
                                            const std::map<std::string, std::string>& got) {
  std::vector<std::string> out;
  for (const auto& [name, bytes] : expected) {
    const auto it = got.find(name);
    if (it == got.end()) out.push_back(name + " missing");
    else if (it->second != bytes) out.push_back(name + " differs");
  }
  for (const auto& [name, bytes] : got)
    if (!expected.contains(name)) out.push_back(name + " extra");
  return out;
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

nlohmann::json report_without_video(const fs::path& dir) {
  auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  j.erase("video");
  j.erase("outputs");
  j.erase("provenance");
  return j;
}

std::vector<double> seeded_moments(unsigned seed, int count, double wall) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0.1, 0.9);
  std::vector<double> at;
  for (int k = 0; k < count; ++k) at.push_back(moment(rng) * wall);
  return at;
}

CliResult run_sfrida_signalled_at(const std::vector<std::string>& args, double at, int signal) {
  const auto start = std::chrono::steady_clock::now();
  return run_sfrida_and_signal(
      args, [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= at; },
      signal);
}

CliResult run_sfrida_signalled_during(const std::vector<std::string>& args, double& at, int signal, const fs::path& out) {
  CliResult r;
  for (int attempt = 0; attempt < 4; ++attempt, at *= 0.5) {
    r = run_sfrida_signalled_at(args, at, signal);
    if (r.signal_sent) return r;
    std::printf("the run ended before the signal at %.2f s: again with half the time\n", at);
    fs::remove_all(out);
  }
  return r;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

}  // namespace sfrida::test
