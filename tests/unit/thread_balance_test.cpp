// The force pass's split of pairs among threads (thread_balance.hpp): it follows the threads'
// measured speeds, slowly enough that one slow pass hardly moves it, and never starves a thread.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "dem/pass/thread_balance.hpp"

namespace {

// One pass of `total` pairs split by `share` among threads of the given speeds (pairs per
// second): each thread's pairs and the seconds they take.
struct Pass {
  std::vector<std::uint32_t> pairs;
  std::vector<double> seconds;
};
Pass pass_of(const std::vector<double>& share, const std::vector<double>& speed,
             std::uint32_t total = 100000) {
  Pass p;
  for (std::size_t t = 0; t < share.size(); ++t) {
    p.pairs.push_back(static_cast<std::uint32_t>(share[t] * total));
    p.seconds.push_back(p.pairs.back() / speed[t]);
  }
  return p;
}

void rebalance(std::vector<double>& share, const Pass& p) {
  dem::pass::rebalance_shares(share, p.pairs, p.seconds);
}

TEST(ThreadBalance, EqualSpeedsKeepEqualShares) {
  std::vector<double> share;
  const Pass p = pass_of({0.5, 0.5}, {1.0e7, 1.0e7});
  for (int k = 0; k < 50; ++k) rebalance(share, p);
  ASSERT_EQ(share.size(), 2u);
  EXPECT_NEAR(share[0], 0.5, 1e-12);
  EXPECT_NEAR(share[1], 0.5, 1e-12);
}

TEST(ThreadBalance, SharesFollowSpeedsUntilTheThreadsTakeEqualTime) {
  // Three threads, the first twice as fast as the others: shares 1/2, 1/4, 1/4 balance them.
  std::vector<double> share{1.0 / 3, 1.0 / 3, 1.0 / 3};
  const std::vector<double> speed{2.0e7, 1.0e7, 1.0e7};
  for (int k = 0; k < 200; ++k) rebalance(share, pass_of(share, speed));
  EXPECT_NEAR(share[0], 0.5, 2e-4);
  EXPECT_NEAR(share[1], 0.25, 2e-4);
  EXPECT_NEAR(share[2], 0.25, 2e-4);
  const Pass p = pass_of(share, speed);
  EXPECT_NEAR(p.seconds[0] / p.seconds[1], 1.0, 2e-3);
  double total = 0.0;
  for (double s : share) total += s;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(ThreadBalance, OneSlowPassMovesTheSplitByAtMostOnePercent) {
  std::vector<double> share{0.5, 0.5};
  Pass p = pass_of(share, {1.0e7, 1.0e7});
  p.seconds[1] *= 100.0;  // thread 1 was preempted for most of this pass
  rebalance(share, p);
  EXPECT_NEAR(share[0], 0.51, 1e-12);
  EXPECT_NEAR(share[1], 0.49, 1e-12);
}

TEST(ThreadBalance, AVeryBusyCoreKeepsAQuarterOfAnEqualShare) {
  std::vector<double> share{0.5, 0.5};
  for (int k = 0; k < 500; ++k) rebalance(share, pass_of(share, {1.0e7, 1.0e4}));
  EXPECT_GT(share[1], 0.12);
  EXPECT_LT(share[1], 0.13);
  EXPECT_NEAR(share[0] + share[1], 1.0, 1e-12);
}

TEST(ThreadBalance, NoMeasurementLeavesTheSharesAsTheyAre) {
  std::vector<double> share{0.6, 0.4};
  const std::vector<std::uint32_t> pairs{1000, 0};
  const std::vector<double> seconds{1e-4, 1e-4};
  dem::pass::rebalance_shares(share, pairs, seconds);  // thread 1 had no pairs
  EXPECT_EQ(share, (std::vector<double>{0.6, 0.4}));
  const std::vector<std::uint32_t> some{1000, 1000};
  const std::vector<double> untimed{1e-4, 0.0};
  dem::pass::rebalance_shares(share, some, untimed);
  EXPECT_EQ(share, (std::vector<double>{0.6, 0.4}));
}

}  // namespace
