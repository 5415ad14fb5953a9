#pragma once
/// Writes that never leave a half-written file: temporary file + rename.
#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sfrida {

/// Writes `bytes` to `path` through `path.tmp-<pid>` and a rename.
/// Throws InputError naming the path when the folder is missing or unwritable.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

/// JSON with two-space indent and a final newline, written atomically.
void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& value);

/// Creates the output folder (and parents); throws InputError when it cannot,
/// or when `path` exists and is not a folder.
void ensure_output_dir(const std::filesystem::path& path);

/// Reads a whole file; throws InputError("file", "", "cannot read ...").
std::string read_file(const std::filesystem::path& path);

}  // namespace sfrida
