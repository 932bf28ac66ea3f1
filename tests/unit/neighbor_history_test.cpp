// The contact history is stored per pair of the neighbour list and re-matched by the balls' stable
// tags whenever the list is rebuilt, which also re-sorts the balls (docs/ARCHITECTURE.md). The
// stored value is the shear force on the pair's owner, so when a rebuild makes the other ball the
// owner the value must change sign; ball-wall history follows the ball's tag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace {

using dem::Vec3;

// A distinct, antisymmetric value for the pair (a, b): the force on a; f(b, a) = -f(a, b).
Vec3 pair_value(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  const Vec3 v{lo + 0.25, hi + 0.5, 1.0 + lo * hi};
  return a == lo ? v : -v;
}
Vec3 wall_value(std::size_t wall, std::uint32_t tag) {
  return {tag + 0.125, -1.0 * tag, wall + 2.0};
}

// A block of touching balls on a floor, in a deliberately scrambled creation order, so that the
// cell sort permutes them.
dem::Particles make_block() {
  dem::Particles p;
  const double r = 1.0e-3, spacing = 1.95e-3;
  std::vector<Vec3> sites;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) sites.push_back({i * spacing, j * spacing, r + k * spacing});
    }
  }
  for (std::size_t s = 0; s < sites.size(); ++s) {
    p.add(static_cast<std::int64_t>(s), sites[(s * 17) % sites.size()], r, 2670.0, 0);
  }
  return p;
}

std::vector<dem::Wall> make_floor() {
  dem::PlaneWall floor;
  floor.normal = {0.0, 0.0, 1.0};
  return {dem::Wall{"floor", floor, 1e5, 1e5, 0.3, {}}};
}

// Every pair of the list by (owner tag, partner tag).
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_by_tag(const dem::NeighborList& nl,
                                                                  const dem::Particles& p) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i + 1 < nl.offset.size(); ++i) {
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
      out.push_back({p.tag[i], p.tag[nl.partner[k]]});
  }
  return out;
}

TEST(NeighborHistory, SurvivesARebuildThatReordersBalls) {
  dem::Particles p = make_block();
  const std::vector<dem::Wall> walls = make_floor();
  dem::NeighborList nl(0.2e-3);
  nl.rebuild(p, walls);
  ASSERT_GT(nl.partner.size(), 20u);
  ASSERT_EQ(nl.walls.size(), 1u);
  ASSERT_EQ(nl.walls[0].ball.size(), 16u) << "the bottom layer are the floor's candidates";

  // Give every pair and wall candidate its own history value.
  for (std::uint32_t i = 0; i + 1 < nl.offset.size(); ++i) {
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      nl.shear_N[k] = pair_value(p.tag[i], p.tag[nl.partner[k]]);
    }
  }
  for (std::size_t k = 0; k < nl.walls[0].ball.size(); ++k) {
    nl.walls[0].shear_N[k] = wall_value(0, p.tag[nl.walls[0].ball[k]]);
  }
  const auto before = pairs_by_tag(nl, p);
  const std::vector<std::uint32_t> tags_before = p.tag;

  // Mirror the block in x and y: every distance, hence every pair and wall contact, is kept, but
  // the cell order reverses, so the rebuild re-sorts the balls and hands many pairs to the other
  // ball as owner.
  for (Vec3& x : p.position_m) x = {-x.x, -x.y, x.z};
  nl.rebuild(p, walls);
  EXPECT_NE(p.tag, tags_before) << "the rebuild should have re-sorted the balls";
  const auto after = pairs_by_tag(nl, p);
  ASSERT_EQ(after.size(), before.size());

  std::size_t owner_changes = 0;
  for (std::uint32_t i = 0; i + 1 < nl.offset.size(); ++i) {
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const std::uint32_t a = p.tag[i], b = p.tag[nl.partner[k]];
      const Vec3 want = pair_value(a, b);
      EXPECT_EQ(nl.shear_N[k].x, want.x) << "pair " << a << "-" << b;
      EXPECT_EQ(nl.shear_N[k].y, want.y) << "pair " << a << "-" << b;
      EXPECT_EQ(nl.shear_N[k].z, want.z) << "pair " << a << "-" << b;
      owner_changes +=
          std::find(before.begin(), before.end(), std::make_pair(a, b)) == before.end();
    }
  }
  EXPECT_GT(owner_changes, 0u) << "the test should exercise a change of owner";
  ASSERT_EQ(nl.walls[0].ball.size(), 16u);
  for (std::size_t k = 0; k < nl.walls[0].ball.size(); ++k) {
    const std::uint32_t tag = p.tag[nl.walls[0].ball[k]];
    EXPECT_EQ(nl.walls[0].shear_N[k].x, wall_value(0, tag).x) << "wall candidate " << tag;
    EXPECT_EQ(nl.walls[0].shear_N[k].y, wall_value(0, tag).y) << "wall candidate " << tag;
  }
  // Positions moved with the balls: each tag still sits where the mirror put it.
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(nl.position_at_build_m[i].x, p.position_m[i].x);
  }
}

TEST(NeighborHistory, PairThatLeavesTheListStartsAfresh) {
  dem::Particles p;
  p.add(1, {0.0, 0.0, 0.0}, 1e-3, 2670.0, 0);
  p.add(2, {1.9e-3, 0.0, 0.0}, 1e-3, 2670.0, 0);
  dem::NeighborList nl(0.2e-3);
  nl.rebuild(p, {});
  ASSERT_EQ(nl.partner.size(), 1u);
  nl.shear_N[0] = {1.0, 2.0, 3.0};
  auto second = [&p]() -> Vec3& { return p.position_m[p.tag[0] == 1 ? 0 : 1]; };
  // Apart beyond r_i + r_j + skin: the pair is dropped ...
  second().x = 5.0e-3;
  nl.rebuild(p, {});
  EXPECT_EQ(nl.partner.size(), 0u);
  // ... and when it comes back its history starts from zero.
  second().x = 1.9e-3;
  nl.rebuild(p, {});
  ASSERT_EQ(nl.partner.size(), 1u);
  EXPECT_EQ(nl.shear_N[0].x, 0.0);
  EXPECT_EQ(nl.shear_N[0].y, 0.0);
  EXPECT_EQ(nl.shear_N[0].z, 0.0);
}

TEST(NeighborHistory, ReverseListSeesEveryPairOnceFromThePartner) {
  dem::Particles p = make_block();
  dem::NeighborList nl(0.2e-3);
  nl.rebuild(p, make_floor());
  ASSERT_EQ(nl.reverse_offset.size(), p.size() + 1);
  std::vector<int> seen(nl.partner.size(), 0);
  for (std::uint32_t j = 0; j < p.size(); ++j) {
    for (std::uint32_t k = nl.reverse_offset[j]; k < nl.reverse_offset[j + 1]; ++k) {
      const std::uint32_t pair = nl.reverse_pair[k];
      EXPECT_EQ(nl.partner[pair], j);
      ++seen[pair];
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
}

}  // namespace
