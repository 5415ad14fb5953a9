#pragma once
// A small plan for the CLI tests that need one on file.
#include <filesystem>

namespace sfrida::test {

/// Writes a reachable three-stroke, two-colour plan on the default canvas to
/// `file` and returns `file`.
std::filesystem::path write_three_stroke_plan(const std::filesystem::path& file);

}  // namespace sfrida::test
