// Placeholder until its issue lands: the subcommand exists and says so.
#include "commands.hpp"
#include "sfrida/planner/error.hpp"

namespace sfrida::app {

void add_encode_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("encode", "(not built yet)");
  cmd->callback([] { throw RuntimeFailure("sfrida encode is not built yet"); });
}

}  // namespace sfrida::app
