#include "apps/sweep_test_util.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "sfrida/stroke/brush_model.hpp"

extern char** environ;

namespace sfrida::test {

namespace fs = std::filesystem;

fs::path write_truth(const fs::path& dir) {
  planner::BrushModel m;
  m.width_min = 0.002;
  m.width_max = 0.006;
  m.width_gamma = 1.5;
  m.opacity = 0.85;
  m.length_gain = 1.08;
  const fs::path p = dir / "truth.json";
  planner::write_brush_model(p, m);
  return p;
}

fs::path write_grid(const fs::path& dir, const fs::path& truth, bool bad_count, const std::string& grid_size,
                    const std::string& name, int fit_iterations) {
  nlohmann::json g;
  g["format"] = "sfrida.sweep";
  g["version"] = 1;
  g["brush"] = source_path("models/brushes/round_8mm.json").string();
  g["axes"] = nlohmann::json::array(
      {{{"field", "bristle_stiffness"}, {"values", {0.004, 0.012}}},
       {{"field", "bristle_count"}, {"values", bad_count ? nlohmann::json{16, -3} : nlohmann::json{16, 24}}}});
  g["calibrate_args"] = {"--painter", "model", "--truth-model", truth.string(), "--grid-size", grid_size,
                         "--width", "256", "--iters", std::to_string(fit_iterations), "--photo-width", "700"};
  const fs::path p = dir / name;
  write_text(p, g.dump(2));
  return p;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::vector<std::vector<std::string>> csv_cells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : lines_of(text)) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

ProgramResult run_program(const std::vector<std::string>& args) {
  const fs::path out = fs::temp_directory_path() / ("sfrida_prog_" + std::to_string(::getpid()) + ".txt");
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ProgramResult r;
  if (rc != 0) {
    r.output = "cannot start " + args.front();
    return r;
  }
  int ws = 0;
  ::waitpid(pid, &ws, 0);
  r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  r.output = slurp(out);
  return r;
}

}  // namespace sfrida::test
