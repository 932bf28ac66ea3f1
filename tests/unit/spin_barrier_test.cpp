// SpinBarrier (dem/spin_barrier.hpp): every thread's writes before a wait are seen by every thread
// after it, round after round, and more threads than cores still get through (a waiting thread
// yields its core after spinning a while).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "dem/spin_barrier.hpp"

namespace {

// Each round every thread writes the round number into its own slot, waits, then reads all
// slots: each must hold this round's number (none may lag, none may have gone on to the next
// round, which the second wait prevents).
void check_rounds(std::uint32_t threads, int rounds,
                  std::uint32_t spins = dem::SpinBarrier::kDefaultSpinsBeforeYield) {
  dem::SpinBarrier barrier(spins);
  std::vector<int> slot(threads, -1);
  std::atomic<int> wrong{0};
  std::vector<std::thread> team;
  for (std::uint32_t t = 0; t < threads; ++t) {
    team.emplace_back([&, t] {
      for (int round = 0; round < rounds; ++round) {
        slot[t] = round;
        barrier.wait(threads);
        for (std::uint32_t other = 0; other < threads; ++other) {
          if (slot[other] != round) wrong.fetch_add(1, std::memory_order_relaxed);
        }
        barrier.wait(threads);
      }
    });
  }
  for (std::thread& th : team) th.join();
  EXPECT_EQ(wrong.load(), 0) << threads << " threads: a slot read after the barrier was stale";
}

TEST(SpinBarrier, TwoThreadsSeeEachOthersWrites) { check_rounds(2, 20000); }

TEST(SpinBarrier, MoreThreadsThanCoresGetThrough) {
  const std::uint32_t cores = std::max(1u, std::thread::hardware_concurrency());
  check_rounds(2 * cores + 1, 500);
  check_rounds(2 * cores + 1, 2000, 16);  // as the force pass sets it when oversubscribed
}

// A team of one (every pass at 1 thread) returns at once, round after round; a wait that blocked
// would hang the test until ctest's timeout fails it.
TEST(SpinBarrier, OneThreadNeverWaits) { check_rounds(1, 1000); }

}  // namespace
