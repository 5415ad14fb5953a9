#pragma once
/// The sfrida program's command line: every command on one CLI::App, with
/// --config and the option defaults the run folders record. main() parses
/// argv with it; the Python module (python/) runs execute and calibrate
/// through it, so both take their options through the same code.
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

namespace sfrida::app {

std::unique_ptr<CLI::App> make_sfrida_app();

/// Throws InputError naming `word` and listing the commands when the first
/// word of a command line is not an option and not one of `app`'s commands
/// (CLI11 itself would only say that a subcommand is required).
void check_command_word(const CLI::App& app, const std::string& word);

}  // namespace sfrida::app
