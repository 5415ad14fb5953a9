#pragma once
/// Strict reading of the project's JSON files: every field is checked for type
/// and range, unknown fields are rejected, and every error names the file, the
/// JSON path and the value.
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace sfrida {

/// Parses a JSON file; throws InputError for a missing file or a parse error.
nlohmann::json parse_json_file(const std::filesystem::path& path);

/// A view on one JSON object at `path` inside `file` that remembers which keys
/// were read, so finish() can reject the ones nobody asked for.
class JsonObjectReader {
 public:
  JsonObjectReader(const nlohmann::json& object, std::string file, std::string path);

  /// Checks `"format": name` and `"version": version`.
  void expect_format(std::string_view name, int version);
  /// Checks the format and a version in [oldest, newest]; returns the version.
  int expect_format(std::string_view name, int oldest, int newest);

  bool has(std::string_view key) const;
  /// A required number in [lo, hi]; `unit` is only for the message.
  double number(std::string_view key, double lo, double hi, std::string_view unit = "");
  double number_or(std::string_view key, double fallback, double lo, double hi, std::string_view unit = "");
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  std::uint64_t unsigned_integer(std::string_view key);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  bool boolean_or(std::string_view key, bool fallback);
  /// An array of exactly `size` numbers (any size when size < 0), each in [lo, hi].
  std::vector<double> numbers(std::string_view key, int size, double lo, double hi);
  JsonObjectReader object(std::string_view key);
  /// Each element must be an object; at least `min_size` of them.
  std::vector<JsonObjectReader> objects(std::string_view key, std::size_t min_size = 0);
  /// The raw value (marks the key as read); for free-form fields only.
  const nlohmann::json& raw(std::string_view key);

  /// Rejects any key that was not read.
  void finish() const;

  /// Throws InputError `file: path.key = value: reason`.
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;
  const std::string& file() const { return file_; }
  std::string path_of(std::string_view key) const;

 private:
  const nlohmann::json& field(std::string_view key);
  const nlohmann::json* object_;
  std::string file_, path_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace sfrida
