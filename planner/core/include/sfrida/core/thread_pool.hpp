#pragma once
/// A persistent pool of worker threads for data-parallel loops: the threads
/// start once and wait between calls, so a loop of a few milliseconds does not
/// pay for starting threads every time (the planner runs two per iteration).
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sfrida {

class ThreadPool {
 public:
  /// `threads` >= 1 workers in all, the calling thread included (threads - 1
  /// are started); 0 means std::thread::hardware_concurrency().
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  /// Runs fn(task, worker) for every task in [0, tasks), worker in
  /// [0, threads()), and returns when all are done. Tasks are handed out
  /// dynamically: which worker runs a task changes from call to call, so a
  /// task's result must depend only on the task. Not reentrant: one call at
  /// a time per pool. An exception thrown by fn is rethrown here (the first one).
  void run(int tasks, const std::function<void(int task, int worker)>& fn);

 private:
  void worker_loop(int worker);
  void work(int worker);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int, int)>* job_{nullptr};
  int tasks_{0};
  int next_{0};          ///< next task to hand out (under mutex_)
  int busy_{0};          ///< workers that joined the current job and are still in it
  bool open_{false};     ///< the current job still takes workers
  std::uint64_t generation_{0};
  bool stop_{false};
  std::exception_ptr error_;
};

}  // namespace sfrida
