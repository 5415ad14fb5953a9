#pragma once
/// Writes a run's periodic checkpoints on a thread of their own, so that the
/// simulation hands over the bytes and goes on (docs/reliability.md#atomic-writes).
/// One write at a time, in the order submitted: a submit waits for the
/// write before it. A write's failure is rethrown by the next submit() or
/// wait(), on the caller's thread.
#include <exception>
#include <functional>
#include <thread>

namespace sfrida::app {

class CheckpointWriter {
 public:
  CheckpointWriter() = default;
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  /// Waits for the write in progress (its failure, if any, is dropped: the
  /// run is ending anyway, and the write is atomic either way).
  ~CheckpointWriter();

  /// Waits for the write in progress, then starts `write` on a new thread.
  void submit(std::function<void()> write);
  /// Waits for the write in progress; rethrows its exception.
  void wait();
  /// The wall time the writes took on their thread [s], those waited for.
  double write_seconds() const { return write_seconds_; }

 private:
  std::thread thread_;
  std::exception_ptr failure_;  // set by the thread, read after join()
  double last_seconds_{0.0};    // likewise
  double write_seconds_{0.0};
};

}  // namespace sfrida::app
