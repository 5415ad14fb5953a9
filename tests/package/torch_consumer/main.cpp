// A program on the installed TorchScript plug-ins: it sets libtorch up as the
// plug-ins do and loads the image encoder MODEL (package_test hands it a file
// that is no model: the plug-in must say so, naming it, exit status 2).
//
//   sfrida_torch_consumer MODEL
#include <exception>
#include <iostream>

#include "sfrida/core/error.hpp"
#include "sfrida/torch_guidance/torch_models.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: sfrida_torch_consumer MODEL\n";
    return 2;
  }
  try {
    sfrida::planner::make_torch_deterministic();
    std::cout << "libtorch set up\n" << std::flush;
    const sfrida::planner::TorchImageEncoder encoder(argv[1]);
    std::cout << "loaded, " << encoder.axes().size() << " axes\n";
  } catch (const sfrida::InputError& e) {
    std::cerr << "sfrida_torch_consumer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sfrida_torch_consumer: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
