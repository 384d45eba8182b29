// shared/core/parallel.h: every index runs once, and an exception thrown by a body on a worker thread
// reaches the caller (issue 19: an exception in a worker used to call std::terminate).
#include "core/parallel.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace bf {
namespace {

TEST(CoreParallel, ParallelForRunsEveryIndexOnce) {
  std::vector<std::atomic<int>> hits(1000);
  parallelFor(hits.size(), [&](size_t i) { ++hits[i]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  std::vector<std::atomic<int>> dynamicHits(37);
  parallelForDynamic(dynamicHits.size(), [&](size_t i) { ++dynamicHits[i]; });
  for (const auto& h : dynamicHits) EXPECT_EQ(h.load(), 1);
}

// The last index lies in the last range, which a worker thread runs whenever there are two cores or more.
TEST(CoreParallel, ExceptionOnAWorkerReachesTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> thrownOnWorker{false};
  try {
    parallelFor(100, [&](size_t i) {
      if (i == 99) {
        thrownOnWorker = std::this_thread::get_id() != caller;
        throw std::runtime_error("index 99");
      }
    });
    FAIL() << "no exception reached the caller";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 99");
  }
  if (std::thread::hardware_concurrency() > 1) EXPECT_TRUE(thrownOnWorker.load());
}

TEST(CoreParallel, BadAllocOnAWorkerReachesTheCallerAndTheOthersStop) {
  std::atomic<int> ran{0};
  EXPECT_THROW(parallelForDynamic(100000, [&](size_t i) {
                 ++ran;
                 if (i == 3) throw std::bad_alloc();
                 // Each item takes a while (the whole range would take seconds), so that the other workers
                 // cannot drain it in the moment between the throw and the stop, however the threads are
                 // scheduled (it happened once under ASan on a loaded machine with instant items).
                 std::this_thread::sleep_for(std::chrono::microseconds(20));
               }),
               std::bad_alloc);
  // The other workers stop taking items once one has failed.
  EXPECT_LT(ran.load(), 100000);
}

TEST(CoreParallel, FirstExceptionInTaskOrderWins) {
  try {
    parallelInvoke({[] { throw std::runtime_error("first"); }, [] { throw std::logic_error("second"); }});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "first");
  } catch (...) {
    FAIL() << "not the first task's exception";
  }
}

}  // namespace
}  // namespace bf
