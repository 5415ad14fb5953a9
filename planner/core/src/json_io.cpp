#include "sfrida/core/json_io.hpp"

#include <cmath>
#include <limits>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

std::string short_dump(const nlohmann::json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string range_text(double lo, double hi, std::string_view unit) {
  std::string s = "must be in [" + format_number(lo) + ", " + format_number(hi) + "]";
  if (!unit.empty()) s += std::string(" ") + std::string(unit);
  return s;
}

}  // namespace

nlohmann::json parse_json_file(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw InputError(path.string(), "", std::string("not valid JSON (") + e.what() + ")");
  }
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& object, std::string file, std::string path)
    : object_(&object), file_(std::move(file)), path_(std::move(path)) {
  if (!object.is_object())
    throw InputError(file_, path_.empty() ? "(top level)" : path_ + " = " + short_dump(object),
                     "must be a JSON object");
}

std::string JsonObjectReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void JsonObjectReader::fail(std::string_view key, std::string_view reason) const {
  std::string where = path_of(key);
  if (auto it = object_->find(key); it != object_->end()) where += " = " + short_dump(*it);
  throw InputError(file_, where, std::string(reason));
}

bool JsonObjectReader::has(std::string_view key) const { return object_->contains(key); }

const nlohmann::json& JsonObjectReader::field(std::string_view key) {
  auto it = object_->find(key);
  if (it == object_->end()) throw InputError(file_, path_of(key), "missing required field");
  read_.emplace(key);
  return *it;
}

void JsonObjectReader::expect_format(std::string_view name, int version) { (void)expect_format(name, version, version); }

int JsonObjectReader::expect_format(std::string_view name, int oldest, int newest) {
  const std::string format = string("format");
  if (format != name) fail("format", "expected \"" + std::string(name) + "\"");
  const auto v = field("version");
  const bool known = v.is_number_integer() && v.get<std::int64_t>() >= oldest && v.get<std::int64_t>() <= newest;
  if (!known) {
    const std::string reads = oldest == newest ? "version " + std::to_string(oldest)
                                               : "versions " + std::to_string(oldest) + " to " + std::to_string(newest);
    fail("version", "unsupported version (this build reads " + reads + ")");
  }
  return static_cast<int>(v.get<std::int64_t>());
}

double JsonObjectReader::number(std::string_view key, double lo, double hi, std::string_view unit) {
  const auto& v = field(key);
  if (!v.is_number()) fail(key, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "must be finite");
  if (x < lo || x > hi) fail(key, range_text(lo, hi, unit));
  return x;
}

double JsonObjectReader::number_or(std::string_view key, double fallback, double lo, double hi,
                                   std::string_view unit) {
  return has(key) ? number(key, lo, hi, unit) : fallback;
}

std::int64_t JsonObjectReader::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const auto& v = field(key);
  if (!v.is_number_integer()) fail(key, "must be an integer");
  const auto x = v.get<std::int64_t>();
  if (x < lo || x > hi) fail(key, range_text(static_cast<double>(lo), static_cast<double>(hi), ""));
  return x;
}

std::int64_t JsonObjectReader::integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                          std::int64_t hi) {
  return has(key) ? integer(key, lo, hi) : fallback;
}

std::uint64_t JsonObjectReader::unsigned_integer(std::string_view key) {
  const auto& v = field(key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    fail(key, "must be a non-negative integer");
  return v.get<std::uint64_t>();
}

std::string JsonObjectReader::string(std::string_view key) {
  const auto& v = field(key);
  if (!v.is_string()) fail(key, "must be a string");
  return v.get<std::string>();
}

std::string JsonObjectReader::string_or(std::string_view key, std::string fallback) {
  return has(key) ? string(key) : fallback;
}

bool JsonObjectReader::boolean_or(std::string_view key, bool fallback) {
  if (!has(key)) return fallback;
  const auto& v = field(key);
  if (!v.is_boolean()) fail(key, "must be true or false");
  return v.get<bool>();
}

std::vector<double> JsonObjectReader::numbers(std::string_view key, int size, double lo, double hi) {
  const auto& v = field(key);
  if (!v.is_array()) fail(key, "must be an array of numbers");
  if (size >= 0 && v.size() != static_cast<std::size_t>(size))
    fail(key, "must hold exactly " + std::to_string(size) + " numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& e = v[i];
    const std::string where = path_of(key) + "[" + std::to_string(i) + "] = " + short_dump(e);
    if (!e.is_number()) throw InputError(file_, where, "must be a number");
    const double x = e.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) throw InputError(file_, where, range_text(lo, hi, ""));
    out.push_back(x);
  }
  return out;
}

JsonObjectReader JsonObjectReader::object(std::string_view key) {
  const auto& v = field(key);
  if (!v.is_object()) fail(key, "must be a JSON object");
  return JsonObjectReader(v, file_, path_of(key));
}

std::vector<JsonObjectReader> JsonObjectReader::objects(std::string_view key, std::size_t min_size) {
  const auto& v = field(key);
  if (!v.is_array()) fail(key, "must be an array");
  if (v.size() < min_size)
    fail(key, min_size == 1 ? "must not be empty" : "must hold at least " + std::to_string(min_size) + " entries");
  std::vector<JsonObjectReader> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out.emplace_back(v[i], file_, path_of(key) + "[" + std::to_string(i) + "]");
  return out;
}

const nlohmann::json& JsonObjectReader::raw(std::string_view key) { return field(key); }

void JsonObjectReader::finish() const {
  for (auto it = object_->begin(); it != object_->end(); ++it)
    if (!read_.contains(it.key())) {
      std::string where = path_of(it.key()) + " = " + short_dump(it.value());
      throw InputError(file_, where, "unknown field");
    }
}

}  // namespace sfrida
