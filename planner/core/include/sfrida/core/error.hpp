#pragma once
/// Errors of bad input: files, fields, command-line values.
#include <stdexcept>
#include <string>

namespace sfrida {

/// Bad input. Thrown at boundaries (files, CLI, validation) and caught once in
/// apps/, which prints what() and exits with status 2.
/// what() reads `file: path: reason`, e.g.
/// `plan.json: strokes[12].length = 0.4: must be in [0.0025, 0.1] m`.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string path, std::string reason);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, path_, reason_;
};

/// A failure of the system rather than of its input (e.g. the simulation went
/// unstable). apps/ prints it and exits with status 1.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Shortest decimal form of a number that reads back to the same double.
std::string format_number(double value);

}  // namespace sfrida
