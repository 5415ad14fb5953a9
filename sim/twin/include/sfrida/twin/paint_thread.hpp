#pragma once
// The paint's steps on a thread of their own, beside the physics
// (docs/performance.md#the-painting-run). The simulation thread hands over
// each step's contacts and goes on; the steps are applied in order, so the
// paint and the load end with the same bits as in line. Whatever reads the
// paint or the load (a video frame, a photo, a checkpoint, a segment's end)
// settles first.
//
// No lock is taken per step: the thread may be kept off the cores by the
// video's drawing, and the simulation should not wait for a thread that
// holds a lock while it is not running. The counts below are atomics, and a
// settle() applies on the calling thread the steps the thread has not taken,
// so it waits at most for the one step in hand.
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "sfrida/twin/paint_deposition.hpp"

namespace sfrida::sim {

class PaintThread {
 public:
  /// `deposition` (and the paint and load it changes) must outlive this.
  explicit PaintThread(PaintDeposition& deposition);
  ~PaintThread();  ///< abandons the steps not yet applied
  PaintThread(const PaintThread&) = delete;
  PaintThread& operator=(const PaintThread&) = delete;

  /// Queues one step (its contacts are copied); waits only when the queue is
  /// full. Rethrows what an earlier step threw. From one thread only.
  void push(const TuftContacts& contacts, double h, double now, double pass_start);
  /// Applies every queued step (the one the thread is applying on the
  /// thread, the rest on the caller's) and returns what the steps since the
  /// last restart() did, summed in their order (as in line, to the bit).
  /// Rethrows what a step threw. Until the next push(), the paint and the
  /// load are the caller's to read and change. From the thread that pushes.
  const SegmentPaint& settle();
  /// Sums from zero again; only when settled.
  void restart() { totals_ = {}; }

 private:
  struct Slot {
    TuftContacts contacts;
    double h{}, now{}, pass_start{};
  };
  void apply_steps();  // the thread's loop
  void apply(long k);  // step k, by whichever thread claimed it
  void rethrow_failure();
  PaintDeposition& deposition_;
  std::vector<Slot> slots_;  // a ring: step k is slots_[k % size]
  // Counts of steps: queued, taken by a thread, applied. A claim starts
  // where the last one ended, and is applied after it.
  std::atomic<long> pushed_{0}, claimed_{0}, applied_{0};
  std::atomic<long> wakes_{0};  // the thread sleeps on it when there is nothing to take
  std::atomic<bool> stopping_{false}, failed_{false};
  SegmentPaint totals_;  // since the last restart; written by the one thread applying a step
  std::mutex failure_mutex_;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace sfrida::sim
