#include "paint/checkpoint_writer.hpp"

#include <utility>

#include "sfrida/core/stopwatch.hpp"

namespace sfrida::app {

CheckpointWriter::~CheckpointWriter() {
  if (thread_.joinable()) thread_.join();
}

void CheckpointWriter::submit(std::function<void()> write) {
  wait();
  thread_ = std::thread([this, write = std::move(write)] {
    const auto t = SteadyClock::now();
    try {
      write();
    } catch (...) {
      failure_ = std::current_exception();
    }
    last_seconds_ = seconds_since(t);
  });
}

void CheckpointWriter::wait() {
  if (!thread_.joinable()) return;
  thread_.join();
  write_seconds_ += std::exchange(last_seconds_, 0.0);
  if (failure_ != nullptr) std::rethrow_exception(std::exchange(failure_, nullptr));
}

}  // namespace sfrida::app
