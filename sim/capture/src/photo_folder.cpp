#include "sfrida/capture/photo_folder.hpp"

#include <optional>
#include <system_error>
#include <thread>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Size and modification time: a photo still being written changes between two looks.
struct FileState {
  std::uintmax_t size{};
  fs::file_time_type mtime{};
  bool operator==(const FileState&) const = default;
};

std::optional<FileState> state_of(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) return std::nullopt;
  const auto mtime = fs::last_write_time(p, ec);
  if (ec) return std::nullopt;
  return FileState{size, mtime};
}

}  // namespace

std::string PhotoFolder::hint(int k) const { return wait_.missing_hint ? ": " + wait_.missing_hint(k) : ""; }

std::string photo_name(int k) {
  const std::string digits = std::to_string(k);
  return "photo_" + std::string(digits.size() < 2 ? 2 - digits.size() : 0, '0') + digits + ".png";
}

PhotoFolder::PhotoFolder(std::filesystem::path dir, PhotoWait wait) : dir_(std::move(dir)), wait_(std::move(wait)) {
  if (!(wait_.timeout_s >= 0.0)) throw std::invalid_argument("PhotoFolder: timeout_s must be >= 0");
  if (!(wait_.poll_s > 0.0)) throw std::invalid_argument("PhotoFolder: poll_s must be > 0");
}

fs::path PhotoFolder::path_of(int k) const {
  const fs::path png = dir_ / photo_name(k);
  if (fs::exists(png)) return png;
  for (const char* ext : {".jpg", ".jpeg"}) {
    fs::path other = png;
    other.replace_extension(ext);
    if (fs::exists(other)) return other;
  }
  return png;
}

bool PhotoFolder::has(int k) const { return fs::exists(path_of(k)); }

Image PhotoFolder::next() {
  const int k = next_;
  Image photo;
  if (wait_.timeout_s <= 0.0) {
    if (!has(k))
      throw InputError(path_of(k).string(), "", "missing (also looked for .jpg and .jpeg)" +
                                                    hint(k));
    photo = read_image(path_of(k));
  } else {
    photo = wait_for(k);
  }
  ++next_;
  return photo;
}

// Polls until the photo is there and has stopped changing for one poll
// period (a camera or a copy may still be writing it), then reads it; a file
// that does not decode yet is tried again until the deadline.
Image PhotoFolder::wait_for(int k) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(wait_.timeout_s);
  const auto period = std::chrono::duration<double>(wait_.poll_s);
  if (!has(k) && wait_.on_wait) wait_.on_wait(k, path_of(k));
  std::optional<FileState> seen;
  std::optional<InputError> last_error;
  for (;;) {
    if (wait_.on_poll) wait_.on_poll();
    const fs::path p = path_of(k);
    const std::optional<FileState> now = state_of(p);
    if (now && seen && *now == *seen && now->size > 0) {
      try {
        return read_image(p);
      } catch (const InputError& e) {
        last_error = e;  // still being written, or not an image: look again
      }
    }
    seen = now;
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(period);
  }
  if (last_error) throw *last_error;
  throw InputError(path_of(k).string(), "",
                   "did not appear within " + format_number(wait_.timeout_s) + " s" + hint(k));
}

}  // namespace sfrida::sim
