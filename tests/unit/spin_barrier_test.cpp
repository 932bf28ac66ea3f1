// SpinBarrier (dem/spin_barrier.hpp): every thread's writes before a wait are seen by every thread
// after it, round after round, and more threads than cores still get through (a waiting thread
// yields its core after spinning a while). SpinFlags: a thread that waits for another's flag to
// reach a pass sees what that thread wrote before raising it, and a copy starts without flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "dem/pass/spin_barrier.hpp"

namespace {

// Each round every thread writes the round number into its own slot, waits, then reads all
// slots: each must hold this round's number (none may lag, none may have gone on to the next
// round, which the second wait prevents).
void check_rounds(std::uint32_t threads, int rounds,
                  std::uint32_t spins = dem::pass::SpinBarrier::kDefaultSpinsBeforeYield) {
  dem::pass::SpinBarrier barrier(spins);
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

TEST(SpinBarrier, TwoThreadsSeeEachOthersWrites) {
  check_rounds(2, 20000);
}

TEST(SpinBarrier, MoreThreadsThanCoresGetThrough) {
  const std::uint32_t cores = std::max(1u, std::thread::hardware_concurrency());
  check_rounds(2 * cores + 1, 500);
  check_rounds(2 * cores + 1, 2000, 16);  // as the force pass sets it when oversubscribed
}

// A team of one (every pass at 1 thread) returns at once, round after round; a wait that blocked
// would hang the test until ctest's timeout fails it.
TEST(SpinBarrier, OneThreadNeverWaits) {
  check_rounds(1, 1000);
}

// A chain as the force pass makes it: thread t waits for thread t - 1's flag to reach the pass,
// reads what t - 1 wrote for that pass, writes its own and raises its flag; the pass after, the
// chain starts again. Any value read stale counts as wrong. Run with more threads than cores too.
void check_chain(std::uint32_t threads, std::uint64_t passes, std::uint32_t spins) {
  dem::pass::SpinFlags flags;
  flags.ensure(threads);
  dem::pass::SpinBarrier barrier(spins);
  std::vector<std::uint64_t> value(threads, 0);
  std::atomic<int> wrong{0};
  std::vector<std::thread> team;
  for (std::uint32_t t = 0; t < threads; ++t) {
    team.emplace_back([&, t] {
      for (std::uint64_t pass = 1; pass <= passes; ++pass) {
        if (t > 0) {
          flags.wait(t - 1, pass, spins);
          if (value[t - 1] != pass * 1000 + (t - 1)) wrong.fetch_add(1, std::memory_order_relaxed);
        }
        value[t] = pass * 1000 + t;
        flags.raise(t, pass);
        barrier.wait(threads);  // no thread writes the next pass's value before all have read
      }
    });
  }
  for (std::thread& th : team) th.join();
  EXPECT_EQ(wrong.load(), 0) << threads << " threads: a value read after its flag was stale";
}

TEST(SpinFlags, EachThreadSeesThePreviousThreadsWrites) {
  check_chain(2, 20000, dem::pass::SpinBarrier::kDefaultSpinsBeforeYield);
  const std::uint32_t cores = std::max(1u, std::thread::hardware_concurrency());
  check_chain(2 * cores + 1, 500, 16);
}

// A copy holds no flags (they belong to the passes being run); made again, they start at zero, so
// a wait for pass 0 returns at once and one for pass 1 waits for the raise.
TEST(SpinFlags, ACopyStartsWithoutFlags) {
  dem::pass::SpinFlags flags;
  flags.ensure(2);
  flags.raise(0, 7);
  dem::pass::SpinFlags copy = flags;
  copy.ensure(2);
  copy.wait(0, 0, 16);
  std::atomic<bool> released{false};
  std::thread waiter([&] {
    copy.wait(0, 1, 16);
    released = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(released.load()) << "the copy's flag should start at zero, not at the original's 7";
  copy.raise(0, 1);
  waiter.join();
  EXPECT_TRUE(released.load());
  flags.wait(0, 7, 16);  // the original keeps its own
}

}  // namespace
