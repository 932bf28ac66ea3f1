// Springs in series and the per-pair constants (PFC3D 3.1 convention, docs/PHYSICS.md): a contact's
// stiffness is k = kA kB / (kA + kB), ball-ball friction min(muA, muB), a ball-wall contact takes
// the wall's friction, and the dashpot constant is 2 beta sqrt(k) (times sqrt(m*) per contact).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/material.hpp"

namespace {

dem::Material material(double kn, double ks, double mu) {
  dem::Material m;
  m.normal_stiffness_N_per_m = kn;
  m.shear_stiffness_N_per_m = ks;
  m.friction = mu;
  return m;
}

TEST(Series, TwoSprings) {
  EXPECT_DOUBLE_EQ(dem::series(3.0, 6.0), 2.0);                     // 18 / 9
  EXPECT_DOUBLE_EQ(dem::series(5.0e5, 5.0e5), 2.5e5);               // equal balls: K/2
  EXPECT_DOUBLE_EQ(dem::series(1.0, 1.0e12), 1.0 / (1.0 + 1e-12));  // a stiff partner adds ~nothing
  EXPECT_DOUBLE_EQ(dem::series(2.0, 7.0), dem::series(7.0, 2.0));
}

TEST(MaterialTable, PairConstantsMixTwoMaterials) {
  const dem::Damping damping{0.7, 0.3, 0.0};
  const dem::MaterialTable mt({material(4.0e5, 2.0e5, 0.5), material(1.2e6, 6.0e5, 0.2)}, damping);
  ASSERT_EQ(mt.size(), 2u);
  const dem::PairConstants& ab = mt.pair(0, 1);
  EXPECT_DOUBLE_EQ(ab.kn, 3.0e5);  // 4e5 * 1.2e6 / 1.6e6
  EXPECT_DOUBLE_EQ(ab.ks, 1.5e5);  // 2e5 * 6e5 / 8e5
  EXPECT_DOUBLE_EQ(ab.mu, 0.2);
  EXPECT_DOUBLE_EQ(ab.dashpot_n, 2.0 * 0.7 * std::sqrt(3.0e5));
  EXPECT_DOUBLE_EQ(ab.dashpot_s, 2.0 * 0.3 * std::sqrt(1.5e5));
  const dem::PairConstants& ba = mt.pair(1, 0);
  EXPECT_EQ(ba.kn, ab.kn);
  EXPECT_EQ(ba.ks, ab.ks);
  EXPECT_EQ(ba.mu, ab.mu);
  const dem::PairConstants& aa = mt.pair(0, 0);
  EXPECT_DOUBLE_EQ(aa.kn, 2.0e5);
  EXPECT_DOUBLE_EQ(aa.mu, 0.5);
  EXPECT_EQ(mt.damping().normal_ratio, 0.7);
}

TEST(MaterialTable, WallPairTakesTheWallFriction) {
  const dem::MaterialTable mt({material(5.0e5, 5.0e5, 0.2)}, dem::Damping{0.5, 0.5, 0.0});
  // The paper's cap friction of 10 must reach the contact, not be clipped to the ball's 0.2.
  const dem::PairConstants w = mt.wall_pair(0, 1.0e6, 2.0e6, 10.0);
  EXPECT_DOUBLE_EQ(w.kn, 5.0e5 * 1.0e6 / 1.5e6);
  EXPECT_DOUBLE_EQ(w.ks, 5.0e5 * 2.0e6 / 2.5e6);
  EXPECT_DOUBLE_EQ(w.mu, 10.0);
  EXPECT_DOUBLE_EQ(w.dashpot_n, 2.0 * 0.5 * std::sqrt(w.kn));
}

TEST(MaterialTable, LocalDampingLeavesNoDashpot) {
  const dem::MaterialTable mt({material(5.0e5, 5.0e5, 0.2)}, dem::Damping{0.0, 0.0, 0.7});
  EXPECT_EQ(mt.pair(0, 0).dashpot_n, 0.0);
  EXPECT_EQ(mt.pair(0, 0).dashpot_s, 0.0);
  EXPECT_EQ(mt.damping().local_alpha, 0.7);
}

}  // namespace
