#pragma once
/// What the program was built from, for the provenance of its reports
/// (docs/reliability.md#provenance). Defined in a source that the build
/// generates (cmake/SfridaBuildInfo.cmake) each time it runs.
#include <string_view>

namespace sfrida::app {

/// `git rev-parse HEAD` of the source tree when the program was built, or "unknown".
std::string_view build_git_commit();
/// "clean" or "modified" (tracked files differed from that commit), or "unknown".
std::string_view build_git_tree();

}  // namespace sfrida::app
