// Specimen placement: inside the apparatus, without overlap, the same for the same seed, and a
// request that cannot fit refused at once.
#include <gtest/gtest.h>

#include "dss/feasibility.hpp"
#include "dss/specimen.hpp"
#include "io/input_error.hpp"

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
  EXPECT_THROW(dss::place_balls(spec), io::InputError);
}

}  // namespace
