#include "sfrida/core/error.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace sfrida {
namespace {

std::string compose(const std::string& file, const std::string& path, const std::string& reason) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!path.empty()) out += path + ": ";
  out += reason;
  return out;
}

}  // namespace

InputError::InputError(std::string file, std::string path, std::string reason)
    : std::runtime_error(compose(file, path, reason)),
      file_(std::move(file)),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

}  // namespace sfrida
