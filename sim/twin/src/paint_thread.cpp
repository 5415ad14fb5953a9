#include "sfrida/twin/paint_thread.hpp"

namespace sfrida::sim {
namespace {

/// Steps that may wait for the thread: a few milliseconds of paint work.
constexpr long kSlots = 256;
/// The sleeping thread is woken when this many steps wait: one wake-up per
/// step would cost the simulation thread a system call each.
constexpr long kWakeAfter = 32;

}  // namespace

PaintThread::PaintThread(PaintDeposition& deposition)
    : deposition_(deposition), slots_(static_cast<std::size_t>(kSlots)) {
  thread_ = std::thread([this] { apply_steps(); });
}

PaintThread::~PaintThread() {
  stopping_.store(true);
  wakes_.fetch_add(1);
  wakes_.notify_one();
  thread_.join();
}

void PaintThread::rethrow_failure() {
  if (!failed_.load(std::memory_order_acquire)) return;
  std::lock_guard lock(failure_mutex_);
  std::rethrow_exception(failure_);
}

void PaintThread::push(const TuftContacts& contacts, double h, double now, double pass_start) {
  rethrow_failure();
  const long k = pushed_.load(std::memory_order_relaxed);
  // A full ring: wait for the step that last used this slot.
  for (long a = applied_.load(std::memory_order_acquire); k - a >= kSlots; a = applied_.load(std::memory_order_acquire)) {
    wakes_.fetch_add(1);
    wakes_.notify_one();
    applied_.wait(a, std::memory_order_acquire);
    rethrow_failure();
  }
  Slot& s = slots_[static_cast<std::size_t>(k % kSlots)];
  s.contacts = contacts;  // into the slot's vectors: no allocation once they have grown
  s.h = h;
  s.now = now;
  s.pass_start = pass_start;
  pushed_.store(k + 1, std::memory_order_release);
  if (k + 1 - claimed_.load(std::memory_order_relaxed) == kWakeAfter) {
    wakes_.fetch_add(1, std::memory_order_release);
    wakes_.notify_one();
  }
}

const SegmentPaint& PaintThread::settle() {
  rethrow_failure();
  // The steps the thread has not taken are applied here, after the one it is
  // applying (if any).
  const long end = pushed_.load(std::memory_order_relaxed);
  const long first = claimed_.exchange(end, std::memory_order_acq_rel);
  for (long a = applied_.load(std::memory_order_acquire); a != first && !failed_.load(std::memory_order_acquire);
       a = applied_.load(std::memory_order_acquire))
    applied_.wait(a, std::memory_order_acquire);
  rethrow_failure();
  for (long k = first; k < end; ++k) apply(k);
  applied_.store(end, std::memory_order_release);
  return totals_;
}

void PaintThread::apply(long k) {
  const Slot& s = slots_[static_cast<std::size_t>(k % kSlots)];
  deposition_.step(s.contacts, s.h, s.now, s.pass_start, totals_);
}

void PaintThread::apply_steps() {
  while (!stopping_.load(std::memory_order_acquire)) {
    const long woken = wakes_.load(std::memory_order_acquire);
    long k = claimed_.load(std::memory_order_acquire);
    if (k >= pushed_.load(std::memory_order_acquire)) {
      wakes_.wait(woken, std::memory_order_acquire);  // until the simulation queues enough
      continue;
    }
    // Take step k unless a settle() took it first.
    if (!claimed_.compare_exchange_strong(k, k + 1, std::memory_order_acq_rel)) continue;
    try {
      apply(k);
    } catch (...) {
      {
        std::lock_guard lock(failure_mutex_);
        failure_ = std::current_exception();
      }
      failed_.store(true, std::memory_order_release);
      applied_.store(k + 1, std::memory_order_release);
      applied_.notify_all();
      return;  // later steps are dropped: the run ends with the failure
    }
    applied_.store(k + 1, std::memory_order_release);
    applied_.notify_all();
  }
}

}  // namespace sfrida::sim
