// dem::Particles: one structure of arrays with a stable tag per ball; add() derives mass and
// inertia (sphere: m = 4/3 pi r^3 rho, I = 2/5 m r^2) and permute() moves every array together.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/particles.hpp"

namespace {

using dem::Vec3;

TEST(Particles, AddDerivesMassAndInertia) {
  dem::Particles p;
  p.add(42, {1.0, 2.0, 3.0}, 0.002, 2500.0, 3, {0.1, 0.2, 0.3});
  ASSERT_EQ(p.size(), 1u);
  const double m = 4.0 / 3.0 * std::numbers::pi * 0.002 * 0.002 * 0.002 * 2500.0;
  EXPECT_DOUBLE_EQ(p.mass_kg[0], m);
  EXPECT_DOUBLE_EQ(dem::sphere_mass(0.002, 2500.0), m);
  EXPECT_DOUBLE_EQ(p.inv_mass_per_kg[0], 1.0 / m);
  EXPECT_DOUBLE_EQ(p.inv_inertia_per_kg_m2[0], 1.0 / (0.4 * m * 0.002 * 0.002));
  EXPECT_EQ(p.id[0], 42);
  EXPECT_EQ(p.tag[0], 0u);
  EXPECT_EQ(p.material[0], 3u);
  EXPECT_EQ(p.velocity_m_s[0].y, 0.2);
  EXPECT_EQ(p.spin_rad_s[0].x, 0.0);
  p.add(7, {}, 0.001, 2500.0, 0);
  EXPECT_EQ(p.tag[1], 1u) << "tags are dense, in order of creation";
  EXPECT_EQ(p.velocity_m_s[1].x, 0.0) << "a ball starts at rest by default";
}

TEST(Particles, SetRadiusKeepsDensity) {
  dem::Particles p;
  p.add(1, {}, 0.001, 2670.0, 0);
  p.set_radius(0, 0.002, 2670.0);
  EXPECT_EQ(p.radius_m[0], 0.002);
  EXPECT_DOUBLE_EQ(p.mass_kg[0], dem::sphere_mass(0.002, 2670.0));
  EXPECT_DOUBLE_EQ(p.inv_inertia_per_kg_m2[0], 1.0 / (0.4 * p.mass_kg[0] * 0.002 * 0.002));
}

TEST(Particles, PermuteMovesEveryArrayTogether) {
  dem::Particles p;
  for (int k = 0; k < 5; ++k) {
    const double s = k + 1.0;
    p.add(100 + k, {s, 2 * s, 3 * s}, 0.001 * s, 1000.0, static_cast<std::uint16_t>(k),
          {-s, 0.0, s});
    p.spin_rad_s[k] = {0.0, 10 * s, 0.0};
    p.force_N[k] = {s * s, 0.0, 0.0};
    p.torque_N_m[k] = {0.0, 0.0, -s};
  }
  const dem::Particles before = p;
  const std::vector<std::uint32_t> order = {3, 0, 4, 1, 2};  // new k holds old order[k]
  p.permute(order);
  ASSERT_EQ(p.size(), 5u);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t o = order[k];
    SCOPED_TRACE(k);
    EXPECT_EQ(p.id[k], before.id[o]);
    EXPECT_EQ(p.tag[k], before.tag[o]);
    EXPECT_EQ(p.material[k], before.material[o]);
    EXPECT_EQ(p.radius_m[k], before.radius_m[o]);
    EXPECT_EQ(p.mass_kg[k], before.mass_kg[o]);
    EXPECT_EQ(p.inv_mass_per_kg[k], before.inv_mass_per_kg[o]);
    EXPECT_EQ(p.inv_inertia_per_kg_m2[k], before.inv_inertia_per_kg_m2[o]);
    EXPECT_EQ(p.position_m[k].z, before.position_m[o].z);
    EXPECT_EQ(p.velocity_m_s[k].x, before.velocity_m_s[o].x);
    EXPECT_EQ(p.spin_rad_s[k].y, before.spin_rad_s[o].y);
    EXPECT_EQ(p.force_N[k].x, before.force_N[o].x);
    EXPECT_EQ(p.torque_N_m[k].z, before.torque_N_m[o].z);
  }
  // Applying the inverse permutation restores the original order.
  std::vector<std::uint32_t> inverse(order.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) inverse[order[k]] = k;
  p.permute(inverse);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(p.tag[k], k);
    EXPECT_EQ(p.id[k], before.id[k]);
  }
}

TEST(Particles, PermuteDropsTheBallsTheOrderLeavesOut) {
  dem::Particles p;
  for (int k = 0; k < 5; ++k) {
    const double s = k + 1.0;
    p.add(100 + k, {s, 0.0, 0.0}, 0.001 * s, 1000.0, static_cast<std::uint16_t>(k), {s, 0.0, 0.0});
  }
  const dem::Particles before = p;
  const std::vector<std::uint32_t> order = {4, 1};
  p.permute(order);
  // Every array holds the two kept balls and nothing else.
  ASSERT_EQ(p.size(), 2u);
  for (const std::size_t n :
       {p.id.size(), p.tag.size(), p.velocity_m_s.size(), p.spin_rad_s.size(), p.force_N.size(),
        p.torque_N_m.size(), p.radius_m.size(), p.mass_kg.size(), p.inv_mass_per_kg.size(),
        p.inv_inertia_per_kg_m2.size(), p.material.size()}) {
    EXPECT_EQ(n, 2u);
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_EQ(p.id[k], before.id[order[k]]);
    EXPECT_EQ(p.tag[k], before.tag[order[k]]);  // tags are left as they were
    EXPECT_EQ(p.radius_m[k], before.radius_m[order[k]]);
    EXPECT_EQ(p.velocity_m_s[k].x, before.velocity_m_s[order[k]].x);
  }
}

}  // namespace
