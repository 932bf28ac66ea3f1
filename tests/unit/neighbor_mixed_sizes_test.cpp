// The neighbour list of balls of mixed sizes (dem/neighbor_list.cpp: finer cells, each pair found
// by its larger ball): every pair within r_i + r_j + skin is listed once, as owner < partner with
// the partners of an owner in increasing order, and nothing else; the same list at any thread
// count; and an equal-size list as before (the 27 cells around a ball's own).
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"

namespace {

using dem::Vec3;

// n balls of radii from r_min to ratio x r_min (more small ones than large, as by mass in a
// graded soil), at random in a box, overlapping freely.
dem::Particles random_balls(int n, double ratio, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r_min = 1.0e-3, side = 0.04;
  dem::Particles p;
  for (int i = 0; i < n; ++i) {
    const double f = 1.0 / std::cbrt(1.0 - u(rng) * (1.0 - 1.0 / (ratio * ratio * ratio)));
    p.add(i, {side * u(rng), side * u(rng), 0.5 * side * u(rng)}, r_min * f, 2670.0, 0);
  }
  return p;
}

// The pairs within reach, by tag, from all pairs.
std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const dem::Particles& p,
                                                              double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.radius_m[i] + p.radius_m[j] + skin;
      if (dem::norm2(p.position_m[i] - p.position_m[j]) < reach * reach) {
        out.insert(std::minmax(p.tag[i], p.tag[j]));
      }
    }
  }
  return out;
}

TEST(NeighborMixedSizes, ListsEveryPairWithinReachOnceInOrder) {
  for (double ratio : {1.0, 2.0, 5.0, 10.0}) {
    dem::Particles p = random_balls(3000, ratio, 11);
    const double skin = 0.2e-3;
    dem::NeighborList nl(skin);
    nl.rebuild(p, {});
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    for (std::uint32_t i = 0; i + 1 < nl.offset.size(); ++i) {
      for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
        const std::uint32_t j = nl.partner[k];
        ASSERT_GT(j, i) << "owner before partner";
        ASSERT_EQ(nl.owner[k], i);
        if (k > nl.offset[i] && ratio > 1.0) {
          ASSERT_GT(j, nl.partner[k - 1]) << "in order";
        }
        EXPECT_TRUE(listed.insert(std::minmax(p.tag[i], p.tag[j])).second) << "listed twice";
      }
    }
    EXPECT_EQ(listed, brute_force(p, skin)) << "size ratio " << ratio;
    EXPECT_GT(listed.size(), 3000u) << "a dense enough test";
  }
}

TEST(NeighborMixedSizes, TheSameListAtOneAndTwoThreads) {
  const dem::Particles start = random_balls(4000, 5.0, 3);
  std::vector<std::uint32_t> partner[2], offset[2];
  std::vector<Vec3> order[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    dem::Particles p = start;
    dem::NeighborList nl(0.2e-3);
    nl.rebuild(p, {});
    partner[t - 1] = nl.partner;
    offset[t - 1] = nl.offset;
    order[t - 1] = p.position_m;
  }
  EXPECT_EQ(partner[0], partner[1]);
  EXPECT_EQ(offset[0], offset[1]);
  for (std::size_t i = 0; i < order[0].size(); ++i) ASSERT_EQ(order[0][i].x, order[1][i].x);
}

}  // namespace
