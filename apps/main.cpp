// sfrida: the command-line program. It only wires the libraries together;
// every error of input is caught here, once, and ends with exit status 2.
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "common/sfrida_app.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/core/error.hpp"

int main(int argc, char** argv) {
  const std::unique_ptr<CLI::App> made = sfrida::app::make_sfrida_app();
  CLI::App& app = *made;
  try {
    if (argc > 1) sfrida::app::check_command_word(app, argv[1]);
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const sfrida::InputError& e) {
    std::cerr << "sfrida: error: " << e.what() << "\n";
    return 2;
  } catch (const sfrida::app::Interrupted& e) {
    std::cerr << "sfrida: " << e.what() << "\n";
    return e.exit_status();
  } catch (const sfrida::RuntimeFailure& e) {
    std::cerr << "sfrida: failure: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sfrida: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
