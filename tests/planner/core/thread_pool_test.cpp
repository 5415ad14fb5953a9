#include "sfrida/core/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace sfrida {
namespace {

TEST(ThreadPool, RunsEveryTaskOnceOnEveryCall) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int call = 0; call < 50; ++call) {  // the same workers, call after call
      const int tasks = 1 + call % 7;
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(tasks));
      std::atomic<int> bad_worker{0};
      pool.run(tasks, [&](int t, int worker) {
        runs[static_cast<std::size_t>(t)].fetch_add(1);
        if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
      });
      for (int t = 0; t < tasks; ++t) EXPECT_EQ(runs[static_cast<std::size_t>(t)].load(), 1) << threads << " " << t;
      EXPECT_EQ(bad_worker.load(), 0);
    }
  }
}

TEST(ThreadPool, RethrowsATasksExceptionAndStaysUsable) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.run(8, [](int t, int) {
    if (t == 5) throw std::runtime_error("task 5");
  }), std::runtime_error);
  std::atomic<int> n{0};
  pool.run(8, [&](int, int) { n.fetch_add(1); });
  EXPECT_EQ(n.load(), 8);
}

TEST(ThreadPool, ZeroMeansTheHardwareThreads) {
  const ThreadPool pool(0);
  EXPECT_GE(pool.threads(), 1);
}

}  // namespace
}  // namespace sfrida
