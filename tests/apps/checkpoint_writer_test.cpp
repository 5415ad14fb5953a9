// The run's checkpoint writer (apps/paint/checkpoint_writer.hpp,
// docs/reliability.md#atomic-writes): writes in order, one at a time, and a
// failed write is reported on the caller's thread.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "paint/checkpoint_writer.hpp"

namespace sfrida::app {
namespace {

TEST(CheckpointWriter, WritesOneAtATimeInTheOrderSubmitted) {
  std::vector<int> order;
  {
    CheckpointWriter w;
    for (int i = 0; i < 5; ++i)
      w.submit([&order, i] {
        // The later writes are faster: out of order unless each waits for the one before.
        std::this_thread::sleep_for(std::chrono::milliseconds(10 * (5 - i)));
        order.push_back(i);
      });
    w.wait();
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
    EXPECT_GE(w.write_seconds(), 0.149);  // the writes slept 50 + 40 + 30 + 20 + 10 ms
  }
}

TEST(CheckpointWriter, AFailedWriteIsRethrownOnceByTheNextCall) {
  CheckpointWriter w;
  w.submit([] { throw std::runtime_error("disk full: state.bin"); });
  try {
    w.submit([] {});
    ADD_FAILURE() << "the failure of the first write was not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full: state.bin");
  }
  w.wait();  // reported once; the write after it was never started
  bool ran = false;
  w.submit([&ran] { ran = true; });
  w.wait();
  EXPECT_TRUE(ran);
}

TEST(CheckpointWriter, TheDestructorWaitsForTheWriteInProgress) {
  bool done = false;
  {
    CheckpointWriter w;
    w.submit([&done] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      done = true;
    });
  }
  EXPECT_TRUE(done);
}

}  // namespace
}  // namespace sfrida::app
