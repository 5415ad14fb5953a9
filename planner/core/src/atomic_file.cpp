#include "sfrida/core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

// Writes all of `bytes` to `fd`, retrying on EINTR and short writes.
bool write_all(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::filesystem::path& tmp, const std::string& why) {
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);
  throw InputError(path.string(), "", "cannot write: " + why);
}

// The pid in a temporary's name `<name>.tmp-<pid>[.<ext>]`, or 0 when the
// name is not one of ours.
pid_t temporary_owner(const std::string& name) {
  const auto at = name.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return 0;
  const char* first = name.data() + at + 5;
  const char* last = name.data() + name.size();
  pid_t pid = 0;
  const auto [end, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc() || end == first || pid <= 0) return 0;
  if (end != last && *end != '.') return 0;
  return pid;
}

// Whether process `pid` can still write a file: it exists and is not a
// zombie. A job whose parent was SIGKILLed is reparented, and where nothing
// reaps it (a container whose PID 1 does not wait) it stays a zombie that
// kill(pid, 0) still finds; /proc/<pid>/stat tells (state 'Z' or 'X').
bool process_can_write(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  const auto paren = line.rfind(')');  // the command name may hold spaces and parentheses
  if (paren == std::string::npos || paren + 2 >= line.size()) return true;
  const char state = line[paren + 2];
  return state != 'Z' && state != 'X';
}

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& path, std::string_view extension) {
  return path.string() + ".tmp-" + std::to_string(::getpid()) + std::string(extension);
}

void sync_folder(const std::filesystem::path& folder) {
  const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw InputError(dir.string(), "", std::string("cannot open folder to sync: ") + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems (e.g. a few FUSE ones) do not sync folders: EINVAL is not a write failure.
  if (rc != 0 && err != EINVAL) throw InputError(dir.string(), "", std::string("cannot sync folder: ") + std::strerror(err));
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  // docs/reliability.md#atomic-writes: the bytes reach the disk before the
  // name, and the name before we return (fsync file, rename, fsync folder).
  const std::filesystem::path tmp = temporary_path(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path.string(), "", std::string("cannot write: ") + std::strerror(errno));
  if (!write_all(fd, bytes)) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    fail(path, tmp, why);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    fail(path, tmp, "fsync: " + why);
  }
  if (::close(fd) != 0) fail(path, tmp, std::string("close: ") + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path, tmp, ec.message());
  sync_folder(path.parent_path());
}

void append_file_durably(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw InputError(path.string(), "", std::string("cannot append: ") + std::strerror(errno));
  if (!write_all(fd, bytes) || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw InputError(path.string(), "", "cannot append: " + why);
  }
  if (::close(fd) != 0) throw InputError(path.string(), "", std::string("cannot append: ") + std::strerror(errno));
}

void write_json_atomic(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomic(path, value.dump(2) + "\n");
}

int remove_stale_temporaries(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return 0;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const pid_t owner = temporary_owner(entry.path().filename().string());
    if (owner == 0 || owner == ::getpid()) continue;
    if (process_can_write(owner)) continue;  // a live owner may still be writing it
    std::error_code rm;
    if (std::filesystem::remove(entry.path(), rm)) ++removed;
  }
  return removed;
}

void ensure_output_dir(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), "", "exists and is not a folder");
  std::filesystem::create_directories(path, ec);
  if (ec) throw InputError(path.string(), "", "cannot create output folder: " + ec.message());
  // A folder we cannot write into fails here rather than after hours of work.
  if (::access(path.c_str(), W_OK) != 0)
    throw InputError(path.string(), "", "output folder is not writable");
  remove_stale_temporaries(path);
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "", "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace sfrida
