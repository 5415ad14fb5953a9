#include "sfrida/render/video_writer.hpp"

#include <csignal>
#include <cerrno>
#include <fcntl.h>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::sim {

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, double fps)
    : path_(path), temp_path_(temporary_path(path, ".mp4")), width_(width), height_(height) {
  if (width % 2 != 0 || height % 2 != 0 || width <= 0 || height <= 0)
    throw RuntimeFailure("video: frame size must be even, got " + std::to_string(width) + "x" + std::to_string(height));
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = format_number(fps);
  std::vector<std::string> args = {"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "pipe:0",
                                   "-c:v", "libx264", "-preset", "veryfast", "-crf", "20",
                                   "-pix_fmt", "yuv420p", "-threads", "1", "-bitexact",
                                   "-flags", "+bitexact", "-fflags", "+bitexact", "-map_metadata", "-1",
                                   "-movflags", "+faststart", temp_path_.string()};
  int fds[2];
  if (::pipe(fds) != 0) throw RuntimeFailure("video: pipe() failed");
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw RuntimeFailure("video: fork() failed");
  if (pid_ == 0) {
    // Its own process group: a Ctrl-C at the terminal reaches sfrida only,
    // which then stops ffmpeg and removes its temporary (docs/reliability.md#signals).
    ::setpgid(0, 0);
    // And it dies with sfrida: a SIGKILLed run must not leave an ffmpeg that
    // later recreates the temporary a rerun has removed.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // sfrida died before the prctl
    ::dup2(fds[0], 0);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp("ffmpeg", argv.data());
    ::_exit(127);
  }
  ::close(fds[0]);
  pipe_fd_ = fds[1];
  // A dead ffmpeg must give EPIPE, not kill us.
  std::signal(SIGPIPE, SIG_IGN);
  writer_ = std::thread([this] { pipe_frames(); });
}

void VideoWriter::pipe_frames() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return closing_ || !queued_.empty(); });
    if (queued_.empty()) return;  // closing, and every frame is written
    std::vector<unsigned char> frame = std::move(queued_.front());
    queued_.pop_front();
    lock.unlock();
    changed_.notify_all();  // room in the queue
    const unsigned char* p = frame.data();
    std::size_t left = frame.size();
    bool ok = true;
    while (left > 0) {
      const ssize_t n = ::write(pipe_fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        ok = false;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    lock.lock();
    spare_.push_back(std::move(frame));
    if (!ok) {
      failure_ = "video: ffmpeg stopped reading frames";
      queued_.clear();
      changed_.notify_all();
      return;
    }
  }
}

void VideoWriter::stop_writer(bool abandon) {
  if (!writer_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    if (abandon) queued_.clear();
  }
  changed_.notify_all();
  // An abandoned video: ffmpeg is stopped first, so that a write the thread
  // is blocked in returns (EPIPE).
  if (abandon && pid_ > 0) ::kill(pid_, SIGTERM);
  writer_.join();
}

VideoWriter::~VideoWriter() {
  stop_writer(true);
  if (pipe_fd_ >= 0) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void VideoWriter::write(const RgbFrame& frame) {
  if (pipe_fd_ < 0) throw RuntimeFailure("video: writer is closed");
  if (frame.width != width_ || frame.height != height_) throw RuntimeFailure("video: frame size changed");
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !failure_.empty() || queued_.size() < kMaxQueuedFrames; });
  if (!failure_.empty()) throw RuntimeFailure(failure_);
  std::vector<unsigned char> copy;
  if (!spare_.empty()) {
    copy = std::move(spare_.back());
    spare_.pop_back();
  }
  copy.assign(frame.rgb.begin(), frame.rgb.end());
  queued_.push_back(std::move(copy));
  lock.unlock();
  changed_.notify_all();
  ++frames_;
}

void VideoWriter::close() {
  if (pipe_fd_ < 0) return;
  stop_writer(false);  // every queued frame written
  if (!failure_.empty()) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
    throw RuntimeFailure(failure_);  // the destructor stops ffmpeg and removes the temporary
  }
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
    throw RuntimeFailure(WIFEXITED(status) && WEXITSTATUS(status) == 127 ? "video: the ffmpeg program was not found"
                                                                           : "video: ffmpeg failed");
  }
  // As write_file_atomic: the bytes on disk, then the name.
  const int fd = ::open(temp_path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  std::filesystem::rename(temp_path_, path_);
  sync_folder(path_.parent_path());
}

}  // namespace sfrida::sim
