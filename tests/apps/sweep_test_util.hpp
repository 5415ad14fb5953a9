#pragma once
/// Fixtures of the sweep tests: a small grid whose jobs use the model painter
/// (the planner renderer with a known brush model), so that a job takes
/// seconds; the twin's calibration is tested in tests/sim/calibration/.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {

/// A brush model for the model painter (dir/truth.json).
std::filesystem::path write_truth(const std::filesystem::path& dir);

/// A 2 x 2 grid over bristle_stiffness and bristle_count of the default brush;
/// `bad_count` makes bristle_count -3 in the second column (those jobs fail
/// with exit 2). `grid_size` is calibrate's --grid-size (more strokes: a longer job).
std::filesystem::path write_grid(const std::filesystem::path& dir, const std::filesystem::path& truth, bool bad_count,
                                 const std::string& grid_size = "2x1x3", const std::string& name = "grid.json",
                                 int fit_iterations = 8);

std::vector<std::string> lines_of(const std::string& text);

/// A CSV file as rows of cells (no quoted commas in our files).
std::vector<std::vector<std::string>> csv_cells(const std::string& text);

/// Runs a program (on PATH) and captures stdout + stderr together; the exit status.
struct ProgramResult {
  int status{-1};
  std::string output;
};
ProgramResult run_program(const std::vector<std::string>& args);

}  // namespace sfrida::test
