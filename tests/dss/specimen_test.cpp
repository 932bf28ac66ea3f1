// Specimen placement: inside the apparatus, without overlap, the same for the same seed, and a
// request that cannot fit refused at once.
#include <gtest/gtest.h>

#include <string>

#include "dss/feasibility.hpp"
#include "dss/spec_error.hpp"
#include "dss/specimen.hpp"

namespace {

dss::CaseSpec small_case(std::int64_t n, std::uint64_t seed) {
  dss::CaseSpec spec;
  spec.id = "test";
  spec.specimen.diameter_m = 0.030;
  spec.specimen.height_m = 0.010;
  spec.specimen.n_balls = n;
  spec.specimen.seed = seed;
  return spec;
}

TEST(Specimen, PlacedInsideWithoutOverlap) {
  const dss::CaseSpec spec = small_case(600, 7);
  const dem::Particles p = dss::place_balls(spec);
  ASSERT_EQ(p.size(), 600u);
  const double r = p.radius_m[0];
  EXPECT_NEAR(r, 1e-3 / dss::radius_multiplier(spec), 1e-15);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3& x = p.position_m[i];
    EXPECT_LE(std::hypot(x.x, x.y), 0.015 - r + 1e-15);
    EXPECT_LE(std::abs(x.z), 0.005 - r + 1e-15);
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      ASSERT_GE(dem::norm(p.position_m[j] - x), 2 * r)
          << "balls " << i << " and " << j << " overlap";
    }
  }
}

TEST(Specimen, SameSeedSameSpecimen) {
  const dem::Particles a = dss::place_balls(small_case(300, 3));
  const dem::Particles b = dss::place_balls(small_case(300, 3));
  const dem::Particles c = dss::place_balls(small_case(300, 4));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position_m[i].x, b.position_m[i].x);
    EXPECT_EQ(a.position_m[i].z, b.position_m[i].z);
  }
  EXPECT_NE(a.position_m[0].x, c.position_m[0].x);
}

TEST(Specimen, PaperSpecimenPlaces) {
  // The paper's 10,000 balls in the 70 mm x 20 mm cylinder.
  const dss::CaseSpec spec;
  const dem::Particles p = dss::place_balls(spec);
  EXPECT_EQ(p.size(), 10000u);
  EXPECT_NEAR(dss::fill_fraction(spec.specimen), 0.5442, 1e-4);
}

TEST(Specimen, ImpossiblePlacementRefused) {
  dss::CaseSpec spec = small_case(600, 1);
  spec.generation.radius_multiplier = 1.0;  // place at the full radius: cannot reach 0.54
  spec.specimen.n_balls = static_cast<std::int64_t>(0.58 * dss::specimen_volume_m3(spec.specimen) /
                                                    (4.0 / 3.0 * 3.14159265 * 1e-9));
  try {
    dss::place_balls(spec);
    FAIL() << "the placement was not refused";
  } catch (const dss::SpecError& e) {
    EXPECT_EQ(e.section(), "specimen");
    EXPECT_EQ(e.key(), "n_balls");
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("[specimen] n_balls: could place only ", 0), 0u) << what;
    EXPECT_NE(what.find("expected fewer balls or a larger [generation] radius_multiplier"),
              std::string::npos)
        << what;
  }
}

TEST(Specimen, BallLargerThanTheSpecimenRefused) {
  dss::CaseSpec spec = small_case(1, 1);
  spec.specimen.ball_diameter_m = 0.012;  // taller than the 10 mm specimen at any multiplier
  spec.generation.radius_multiplier = 1.0;
  try {
    dss::place_balls(spec);
    FAIL() << "the placement was not refused";
  } catch (const dss::SpecError& e) {
    EXPECT_EQ(e.section(), "specimen");
    EXPECT_EQ(e.key(), "");
    EXPECT_STREQ(e.what(), "[specimen]: a ball of 12 mm does not fit the specimen");
  }
}

}  // namespace
