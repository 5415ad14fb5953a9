#pragma once
/// Writes that never leave a half-written file and survive a power cut once
/// they return: temporary file, fsync, rename, fsync of the folder
/// (docs/reliability.md#atomic-writes).
#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sfrida {

/// Writes `bytes` to `path` through `path.tmp-<pid>`: fsync of the file,
/// rename, fsync of the folder. Throws InputError naming the path when the
/// folder is missing or unwritable; never leaves the temporary behind.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

/// Appends `bytes` to the existing file `path` and fsyncs it: for a file that
/// only ever grows, whose readers take a prefix of known length (the
/// checkpoint's joints.csv). A crash mid-append leaves that prefix intact.
/// Throws InputError naming the path when it is missing or unwritable.
void append_file_durably(const std::filesystem::path& path, std::string_view bytes);

/// The temporary a writer of `path` in this process uses: `path.tmp-<pid><extension>`.
std::filesystem::path temporary_path(const std::filesystem::path& path, std::string_view extension = "");

/// fsync of a folder, so that a rename in it is durable. Throws InputError.
void sync_folder(const std::filesystem::path& folder);

/// Removes the `*.tmp-<pid>[.ext]` files in `folder` (not recursive) whose
/// process is gone, as a SIGKILL leaves them; returns how many it removed.
int remove_stale_temporaries(const std::filesystem::path& folder);

/// JSON with two-space indent and a final newline, written atomically.
void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& value);

/// Creates the output folder (and parents) and removes stale temporaries in
/// it; throws InputError when it cannot, or when `path` exists and is not a folder.
void ensure_output_dir(const std::filesystem::path& path);

/// Reads a whole file; throws InputError("file", "", "cannot read ...").
std::string read_file(const std::filesystem::path& path);

}  // namespace sfrida
