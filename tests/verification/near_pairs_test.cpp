// The force pass evaluates only the pairs whose gap was below a margin when it last sorted them
// out (NearPairs), and sorts them out again before a far pair could close the margin: by motion,
// by growth of the radii, or by balls moved from outside. A far pair is then still open, so
// skipping it changes nothing; these tests hold runs at different margins (the smallest sorts
// the pairs out nearly every step, the largest evaluates every pair of the list) to the same bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "dem/pass/near_pairs.hpp"
#include "dem/simulation.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;

dem::Simulation column(double margin_of_skin) {
  dem::Simulation sim =
      verification::falling_column(21, 8, 4, 16.0e-3, dem::Damping{0.3, 0.2, 0.0});
  sim.set_near_margin(margin_of_skin);
  return sim;
}

// Pairs of the list that overlap now.
std::size_t touching_pairs(const dem::Simulation& sim) {
  const dem::Particles& p = sim.particles();
  const dem::NeighborList& nl = sim.neighbors();
  std::size_t n = 0;
  for (std::size_t k = 0; k < nl.partner.size(); ++k) {
    const std::uint32_t i = nl.owner[k], j = nl.partner[k];
    n += dem::norm(p.position_m[j] - p.position_m[i]) < p.radius_m[i] + p.radius_m[j];
  }
  return n;
}

constexpr double kMargins[] = {0.01, 0.125, 2.0};

TEST(NearPairs, SkippingTheFarPairsChangesNoBit) {
  verification::ThreadCount count(1);
  std::vector<dem::Simulation> runs;
  for (double m : kMargins) runs.push_back(column(m));
  for (int s = 1; s <= 15000; ++s) {
    for (dem::Simulation& sim : runs) sim.step();
    for (std::size_t r = 1; r < runs.size(); ++r) {
      ASSERT_EQ(verification::ball_difference(runs[0], runs[r]), "")
          << "margins " << kMargins[0] << " and " << kMargins[r] << " of the skin part at step "
          << s;
    }
  }
  EXPECT_GT(touching_pairs(runs[0]), runs[0].particles().size() / 2)
      << "the column should have settled";
  EXPECT_GT(runs[0].neighbors().rebuild_count(), 2u) << "the run should rebuild the list";
  // The smallest margin sorts far more often than the list is rebuilt; the default, more than once
  // per build.
  EXPECT_GT(runs[0].near_pair_sorts(), 10 * runs[0].neighbors().rebuild_count());
  EXPECT_GT(runs[1].near_pair_sorts(), runs[1].neighbors().rebuild_count());
}

// Radius expansion (as the specimen generator grows its balls), faster than the balls move: the
// growth counts toward the margin, so the pairs are sorted out again before a growing far pair
// touches.
TEST(NearPairs, GrowingRadiiChangeNoBit) {
  verification::ThreadCount count(1);
  std::vector<dem::Simulation> runs;
  for (double m : kMargins) runs.push_back(column(m));
  for (int s = 1; s <= 120; ++s) {
    for (dem::Simulation& sim : runs) {
      sim.scale_radii(1.001);
      sim.step();
    }
    for (std::size_t r = 1; r < runs.size(); ++r) {
      ASSERT_EQ(verification::ball_difference(runs[0], runs[r]), "")
          << "margins " << kMargins[0] << " and " << kMargins[r] << " part at step " << s;
    }
  }
  EXPECT_GT(touching_pairs(runs[0]), 100u) << "the growth should have closed gaps";
}

// A ball moved from outside (through writable access) onto a partner it was far from: the pass
// sorts the pairs out afresh instead of trusting the old sort.
TEST(NearPairs, BallsMovedFromOutsideChangeNoBit) {
  verification::ThreadCount count(1);
  std::vector<dem::Simulation> runs;
  for (double m : {0.125, 2.0}) runs.push_back(column(m));
  for (dem::Simulation& sim : runs) sim.run(300);
  ASSERT_EQ(verification::ball_difference(runs[0], runs[1]), "");
  // A pair of the list with a gap of more than half the skin (both runs have the same list).
  const dem::Simulation& view = runs[0];
  const dem::NeighborList& nl = view.neighbors();
  const dem::Particles& p0 = view.particles();
  const auto gap_of = [&](std::size_t k) {
    return dem::norm(p0.position_m[nl.partner[k]] - p0.position_m[nl.owner[k]]) -
           p0.radius_m[nl.owner[k]] - p0.radius_m[nl.partner[k]];
  };
  std::size_t k = 0;
  while (k < nl.partner.size() && gap_of(k) < 0.5 * nl.skin_m()) ++k;
  ASSERT_LT(k, nl.partner.size()) << "no far pair in the list";
  const std::uint32_t i = nl.owner[k], j = nl.partner[k];
  for (dem::Simulation& sim : runs) {
    dem::Particles& p = sim.particles();
    const Vec3 d = p.position_m[j] - p.position_m[i];
    const double reach = p.radius_m[i] + p.radius_m[j] - 0.5e-6;  // 0.5 um of overlap
    p.position_m[j] = p.position_m[i] + d * (reach / dem::norm(d));
    sim.step();
  }
  EXPECT_EQ(verification::ball_difference(runs[0], runs[1]), "");
}

// Sorting out three pairs by hand: overlapping, a gap below the margin, a gap above it.
TEST(NearPairs, SortOutKeepsThePairsBelowTheMargin) {
  dem::Particles p;
  for (double x : {0.0, 1.9e-3, 3.95e-3, 6.1e-3})
    p.add(static_cast<std::int64_t>(p.size()), {x, 0.0, 0.0}, 1.0e-3, 2500.0, 0);
  dem::NeighborList nl(0.2e-3);
  nl.rebuild(p, {});
  ASSERT_EQ(nl.partner.size(), 3u);  // 0-1 (overlap 0.1 mm), 1-2 (gap 0.05 mm), 2-3 (gap 0.15 mm)
  for (Vec3& s : nl.shear_N) s = {1.0, 2.0, 3.0};
  dem::pass::NearPairs near;
  near.sort_out(p, nl, 128, 0.1e-3);
  std::vector<std::uint32_t> kept;
  for (std::uint32_t k : near.pair) kept.push_back(k);
  ASSERT_EQ(kept.size(), 2u);
  for (std::uint32_t k = 0; k < 3; ++k) {
    const bool far = std::find(kept.begin(), kept.end(), k) == kept.end();
    const Vec3 d = p.position_m[nl.partner[k]] - p.position_m[nl.owner[k]];
    const double gap = dem::norm(d) - 2.0e-3;
    EXPECT_EQ(far, gap > 0.1e-3) << "pair " << k << " gap " << gap;
    EXPECT_EQ(nl.shear_N[k].x, far ? 0.0 : 1.0)
        << "a far pair's history is cleared, a near one's kept";
    EXPECT_EQ(near.is_near[k], far ? 0 : 1);
  }
  ASSERT_EQ(near.block_first.size(), 2u);
  EXPECT_EQ(near.block_first[1], 2u);
  EXPECT_TRUE(near.valid_for(nl, 128));
  near.moved_m = 0.05e-3;  // two balls moving 0.05 mm each could close the margin
  EXPECT_FALSE(near.valid_for(nl, 128));
}

// The sort reads the balls through a strided view: from records of twelve doubles (x y z r ...,
// as the force pass keeps them) it finds the same pairs, the same blocks and the same positions as
// from the particle arrays.
TEST(NearPairs, SortOutFromRecordsFindsWhatTheParticleArraysGive) {
  dem::Particles p;
  for (double x : {0.0, 1.9e-3, 3.95e-3, 6.1e-3, 8.05e-3}) {
    p.add(static_cast<std::int64_t>(p.size()), {x, 0.1e-3 * x, 0.0}, 1.0e-3, 2500.0, 0);
  }
  dem::NeighborList nl(0.2e-3);
  nl.rebuild(p, {});
  ASSERT_GE(nl.partner.size(), 4u);
  std::vector<double> record(12 * p.size(), -1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    record[12 * i + 0] = p.position_m[i].x;
    record[12 * i + 1] = p.position_m[i].y;
    record[12 * i + 2] = p.position_m[i].z;
    record[12 * i + 3] = p.radius_m[i];
  }
  dem::pass::NearPairs from_arrays, from_records;
  from_arrays.sort_out(p, nl, 2, 0.1e-3);
  from_records.sort_out(dem::pass::BallPositions{record.data(), 12, record.data() + 3, 12},
                        p.size(), nl, 2, 0.1e-3);
  EXPECT_EQ(from_records.pair, from_arrays.pair);
  EXPECT_EQ(from_records.pair.size(), 3u);  // overlaps of 0.1 and 0.05 mm, gaps of 0.05 and 0.15 mm
  EXPECT_EQ(from_records.partner, from_arrays.partner);
  EXPECT_EQ(from_records.block_first, from_arrays.block_first);
  EXPECT_EQ(from_records.block_reach, from_arrays.block_reach);
  ASSERT_EQ(from_records.position_m.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(from_records.position_m[i].x, p.position_m[i].x);
    EXPECT_EQ(from_records.position_m[i].y, p.position_m[i].y);
  }
}

}  // namespace
