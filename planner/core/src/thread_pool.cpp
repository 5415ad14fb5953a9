#include "sfrida/core/thread_pool.hpp"

#include <algorithm>
#include <exception>

namespace sfrida {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) {
    const unsigned hw = std::thread::hardware_concurrency();
    threads = hw == 0 ? 1 : static_cast<int>(hw);
  }
  threads_ = threads;
  workers_.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

// Tasks are taken one at a time under the lock: a task here is a band of a
// renderer pass (tens of microseconds at least), so the lock is not contended.
void ThreadPool::work(int worker) {
  for (;;) {
    int task = 0;
    {
      std::lock_guard lock(mutex_);
      if (next_ >= tasks_ || error_) return;
      task = next_++;
    }
    try {
      (*job_)(task, worker);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

// A worker joins the job that is open when it wakes, if any. The caller
// closes the job once it has run out of tasks and waits only for the workers
// that joined: on a loaded machine a worker may not get a core for
// milliseconds, and the caller must not wait for one that never started.
void ThreadPool::worker_loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (!open_) continue;
      ++busy_;
    }
    work(worker);
    {
      std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_cv_.notify_one();
    }
  }
}

void ThreadPool::run(int tasks, const std::function<void(int, int)>& fn) {
  if (tasks <= 0) return;
  if (threads_ == 1 || tasks == 1) {
    for (int t = 0; t < tasks; ++t) fn(t, 0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    tasks_ = tasks;
    next_ = 0;
    busy_ = 0;
    open_ = true;
    error_ = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  work(0);
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    open_ = false;  // every task is taken: late workers stay asleep
    done_cv_.wait(lock, [&] { return busy_ == 0; });
    job_ = nullptr;
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace sfrida
