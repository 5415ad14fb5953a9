#pragma once
/// The sfrida program's command line: every command on one CLI::App, with
/// --config and the option defaults the run folders record. main() parses
/// argv with it; the Python module (python/) runs execute and calibrate
/// through it, so both take their options through the same code.
#include <memory>

#include <CLI/CLI.hpp>

namespace sfrida::app {

std::unique_ptr<CLI::App> make_sfrida_app();

}  // namespace sfrida::app
