// The one thread pool: every index exactly once, a task's exception at the caller (the one a
// serial loop would throw), and results that do not depend on the thread count.
#include "experiments/runner/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace armtwin::experiments {
namespace {

// A value of i that takes some work and is known independently: the 64-bit LCG step applied
// i times from 1 (the serial loop below is the second implementation).
uint64_t lcg_power(size_t i) {
  uint64_t x = 1;
  for (size_t k = 0; k < i; ++k) x = x * 6364136223846793005ull + 1442695040888963407ull;
  return x;
}

TEST(ThreadCount, GivenPositiveJobsWhenCountedThenAsGivenAndZeroMeansAtLeastOne) {
  EXPECT_EQ(thread_count(1), 1u);
  EXPECT_EQ(thread_count(7), 7u);
  EXPECT_GE(thread_count(0), 1u);
  EXPECT_EQ(thread_count(-3), thread_count(0));
}

TEST(ParallelFor, GivenAnyThreadCountWhenRunThenEveryIndexRunsExactlyOnce) {
  constexpr size_t kN = 997;
  for (int jobs : {1, 2, 3, 8, 0}) {
    // GIVEN a counter per index
    auto count = std::make_unique<std::atomic<int>[]>(kN);
    for (size_t i = 0; i < kN; ++i) count[i] = 0;
    // WHEN each task counts its index
    parallel_for(kN, jobs, [&](size_t i) { count[i].fetch_add(1); });
    // THEN each counter is exactly one
    for (size_t i = 0; i < kN; ++i) ASSERT_EQ(count[i].load(), 1) << "jobs " << jobs << " i " << i;
  }
}

TEST(ParallelFor, GivenNoIndicesWhenRunThenNoTaskRuns) {
  int calls = 0;
  parallel_for(0, 4, [&](size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, GivenMoreThreadsThanIndicesWhenRunThenEachIndexStillOnce) {
  std::vector<std::atomic<int>> count(3);
  parallel_for(3, 16, [&](size_t i) { count[i].fetch_add(1); });
  for (const auto& c : count) EXPECT_EQ(c.load(), 1);
}

TEST(ParallelFor, GivenATaskThatThrowsWhenRunThenTheCallerCatchesItsException) {
  for (int jobs : {1, 2, 4}) {
    // GIVEN index 17 of 200 throws
    // WHEN run  THEN the caller sees that exception, message and type intact
    try {
      parallel_for(200, jobs, [](size_t i) {
        if (i == 17) throw std::invalid_argument("task 17 failed");
      });
      FAIL() << "no exception with jobs " << jobs;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "task 17 failed");
    }
  }
}

TEST(ParallelFor, GivenSeveralTasksThatThrowWhenRunThenTheLowestIndexIsRethrownAsSerially) {
  // GIVEN every index from 40 on throws its own index (the later ones finish first: less work)
  for (int jobs : {1, 2, 4, 8}) {
    try {
      parallel_for(400, jobs, [](size_t i) {
        if (i >= 40) throw std::runtime_error(std::to_string(i));
        volatile uint64_t sink = lcg_power(20000);
        (void)sink;
      });
      FAIL() << "no exception with jobs " << jobs;
    } catch (const std::runtime_error& e) {
      // THEN the one a serial loop throws: index 40
      EXPECT_EQ(std::string(e.what()), "40") << "jobs " << jobs;
    }
  }
}

TEST(ParallelMap, GivenDifferentThreadCountsWhenMappedThenResultsEqualTheSerialLoop) {
  constexpr size_t kN = 300;
  // GIVEN the values from a serial loop, each step from the one before
  std::vector<uint64_t> serial(kN);
  uint64_t x = 1;
  for (size_t i = 0; i < kN; ++i) {
    serial[i] = x;
    x = x * 6364136223846793005ull + 1442695040888963407ull;
  }
  for (int jobs : {1, 2, 3, 5, 8, 0}) {
    // WHEN each index computes its own value on `jobs` threads
    const auto got = parallel_map<uint64_t>(kN, jobs, lcg_power);
    // THEN in index order, equal to the serial ones
    EXPECT_EQ(got, serial) << "jobs " << jobs;
  }
}

TEST(BackgroundThreads, GivenThreadsStartedWhenJoinedThenAllRanAndTheEarliestErrorIsRethrown) {
  BackgroundThreads bg;
  std::vector<int> ran(4, 0);
  // GIVEN four threads; the second and the fourth throw
  for (int t = 0; t < 4; ++t)
    bg.start([&ran, t] {
      ran[static_cast<size_t>(t)] = 1;
      if (t % 2 == 1) throw std::runtime_error("thread " + std::to_string(t));
    });
  // WHEN joined  THEN every thread ran and the second one's error reaches the caller
  try {
    bg.join();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "thread 1");
  }
  EXPECT_EQ(ran, (std::vector<int>{1, 1, 1, 1}));
  // AND a join with nothing left to wait for is quiet
  EXPECT_NO_THROW(bg.join());
}

}  // namespace
}  // namespace armtwin::experiments
