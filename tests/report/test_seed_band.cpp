// The band over seeds (report/seed_band.hpp) against numbers worked out by hand: three small
// curves sampled at different strains, interpolated onto a common grid, and their mean, sample
// standard deviation, minimum and maximum there.
#include "report/seed_band.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using report::Band;
using report::Curve;
using report::seed_band;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SeedBand, ThreeCurvesOnTheirCommonGrid) {
  // A: 0 -> 2 by x = 1, then flat; B: flat at 1 to x = 0.5, then slope 2; C: y = x.
  // The common range is [0, 2] (A ends first), so 5 points fall at 0, 0.5, 1, 1.5, 2, where
  //   A = 0, 1, 2, 2, 2;   B = 1, 1, 2, 3, 4;   C = 0, 0.5, 1, 1.5, 2.
  const std::vector<Curve> curves = {
      {{0.0, 1.0, 2.0}, {0.0, 2.0, 2.0}},
      {{0.0, 0.5, 2.5}, {1.0, 1.0, 5.0}},
      {{0.0, 4.0}, {0.0, 4.0}},
  };
  const Band b = seed_band(curves, 5);
  EXPECT_EQ(b.curves, 3u);
  ASSERT_EQ(b.x.size(), 5u);
  const double x[] = {0.0, 0.5, 1.0, 1.5, 2.0};
  const double mean[] = {1.0 / 3, 2.5 / 3, 5.0 / 3, 6.5 / 3, 8.0 / 3};
  const double lo[] = {0.0, 0.5, 1.0, 1.5, 2.0};
  const double hi[] = {1.0, 1.0, 2.0, 3.0, 4.0};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(b.x[i], x[i]) << i;
    EXPECT_NEAR(b.mean[i], mean[i], 1e-12) << i;
    EXPECT_NEAR(b.min[i], lo[i], 1e-12) << i;
    EXPECT_NEAR(b.max[i], hi[i], 1e-12) << i;
  }
  // At x = 1: 2, 2, 1 about 5/3 -> squares 1/9 + 1/9 + 4/9, over n - 1 = 2: 1/3.
  EXPECT_NEAR(b.sd[2], std::sqrt(1.0 / 3), 1e-12);
  // At x = 2: 2, 4, 2 about 8/3 -> squares 4/9 + 16/9 + 4/9, over 2: 4/3.
  EXPECT_NEAR(b.sd[4], std::sqrt(4.0 / 3), 1e-12);
}

TEST(SeedBand, OneCurveIsItsOwnBand) {
  const Band b = seed_band({{{0.0, 2.0}, {1.0, 3.0}}}, 3);  // y = 1 + x at 0, 1, 2
  ASSERT_EQ(b.x.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(b.mean[i], 1.0 + b.x[i]);
    EXPECT_DOUBLE_EQ(b.min[i], b.mean[i]);
    EXPECT_DOUBLE_EQ(b.max[i], b.mean[i]);
    EXPECT_DOUBLE_EQ(b.sd[i], 0.0);
  }
}

TEST(SeedBand, NoExtrapolationAndMissingValuesLeftOut) {
  // The first curve starts at 1, so the grid does too; its NaN point is skipped (interpolated
  // across), and a curve with no finite point is not counted.
  const std::vector<Curve> curves = {
      {{1.0, 2.0, 3.0}, {10.0, kNaN, 30.0}},
      {{0.0, 4.0}, {0.0, 40.0}},
      {{0.0, 1.0}, {kNaN, kNaN}},
  };
  const Band b = seed_band(curves, 3);
  EXPECT_EQ(b.curves, 2u);
  ASSERT_EQ(b.x.size(), 3u);
  EXPECT_DOUBLE_EQ(b.x.front(), 1.0);
  EXPECT_DOUBLE_EQ(b.x.back(), 3.0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(b.mean[i], 10.0 * b.x[i], 1e-12) << i;
}

TEST(SeedBand, NothingToCombineGivesAnEmptyBand) {
  EXPECT_TRUE(seed_band({}).x.empty());
  EXPECT_TRUE(seed_band({{{0.0, 1.0}, {0.0, 1.0}}, {{2.0, 3.0}, {0.0, 1.0}}}).x.empty())
      << "ranges that do not overlap";
  const Band point = seed_band({{{0.0, 1.0}, {5.0, 6.0}}, {{1.0, 2.0}, {7.0, 8.0}}});
  ASSERT_EQ(point.x.size(), 1u) << "ranges that meet at x = 1";
  EXPECT_DOUBLE_EQ(point.mean.front(), 6.5);
}

}  // namespace
