// Wall geometry: each shape's contact (gap, unit normal from the ball toward the wall, wall
// velocity at the contact point) and its motion. Expected values are worked out by hand in the
// comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dem/walls.hpp"

namespace {

using dem::Vec3;

constexpr double kTol = 1e-15;  // round-off of a few operations on millimetre-sized numbers

void expect_vec(const Vec3& got, const Vec3& want, double tol = kTol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

TEST(PlaneWall, GapNormalAndVelocity) {
  dem::PlaneWall floor;
  floor.point_m = {0.0, 0.0, -0.01};
  floor.normal = {0.0, 0.0, 1.0};
  floor.velocity_m_s = {0.1, 0.0, -0.002};
  // Centre 0.015 above the plane, radius 0.002: gap 0.013; the wall lies below (-z).
  const dem::WallContact c = floor.contact({0.3, -2.0, 0.005}, 0.002);
  EXPECT_NEAR(c.gap_m, 0.013, kTol);
  expect_vec(c.normal, {0.0, 0.0, -1.0});
  expect_vec(c.wall_velocity_m_s, {0.1, 0.0, -0.002});
  // Overlap: centre 0.001 above the plane, radius 0.002 -> gap -0.001.
  EXPECT_NEAR(floor.contact({0.0, 0.0, -0.009}, 0.002).gap_m, -0.001, kTol);
}

TEST(PlaneWall, InclinedPlane) {
  dem::PlaneWall p;
  const double s = 1.0 / std::sqrt(2.0);
  p.normal = {0.0, s, s};
  // Distance of (0, 0, 0.01) from the plane y + z = 0 is 0.01 / sqrt(2).
  const dem::WallContact c = p.contact({5.0, 0.0, 0.01}, 0.001);
  EXPECT_NEAR(c.gap_m, 0.01 * s - 0.001, kTol);
  expect_vec(c.normal, {0.0, -s, -s});
}

TEST(PlaneWall, AdvanceMovesThePoint) {
  dem::PlaneWall p;
  p.point_m = {0.0, 0.0, 0.02};
  p.normal = {0.0, 0.0, -1.0};
  p.velocity_m_s = {0.003, 0.0, -0.002};
  p.advance(0.5);
  expect_vec(p.point_m, {0.0015, 0.0, 0.019});
}

TEST(CylinderWall, GapAndNormalFromTheAxis) {
  dem::CylinderWall c;
  c.radius_m = 0.035;
  // On the x axis at 0.03 from the axis, radius 0.002: gap 0.035 - 0.03 - 0.002 = 0.003, outward.
  dem::WallContact k = c.contact({0.03, 0.0, 0.1}, 0.002);
  EXPECT_NEAR(k.gap_m, 0.003, kTol);
  expect_vec(k.normal, {1.0, 0.0, 0.0});
  // At (0.018, 0.024): 0.03 from the axis along (0.6, 0.8).
  k = c.contact({0.018, 0.024, -0.5}, 0.002);
  EXPECT_NEAR(k.gap_m, 0.003, kTol);
  expect_vec(k.normal, {0.6, 0.8, 0.0});
  // A ball outside the radius overlaps by more than its radius: gap < -r.
  EXPECT_NEAR(c.contact({0.036, 0.0, 0.0}, 0.002).gap_m, -0.003, kTol);
}

TEST(CylinderWall, TiltedAxis) {
  dem::CylinderWall c;
  const double theta = 0.1;
  c.axis = {std::sin(theta), 0.0, std::cos(theta)};  // DESIGN.md: (sin t, 0, cos t)
  c.radius_m = 0.035;
  c.center_m = {0.001, 0.0, 0.0};
  // 0.05 along the axis plus 0.02 along y (perpendicular to the axis): 0.02 from the axis.
  const Vec3 x = c.center_m + c.axis * 0.05 + Vec3{0.0, 0.02, 0.0};
  const dem::WallContact k = c.contact(x, 0.001);
  EXPECT_NEAR(k.gap_m, 0.035 - 0.02 - 0.001, 1e-14);
  expect_vec(k.normal, {0.0, 1.0, 0.0}, 1e-14);
}

TEST(CylinderWall, RotatingWallVelocityIsVPlusOmegaCrossLever) {
  dem::CylinderWall c;
  c.radius_m = 0.035;
  c.velocity_m_s = {0.01, 0.0, 0.002};
  c.spin_axis = {0.0, 1.0, 0.0};
  c.spin_point_m = {0.0, 0.0, 0.001};
  c.spin_rate_rad_s = 2.5;
  // Ball at (0.034, 0, 0.01), radius 0.002: surface at 0.036, wall at 0.035, gap -0.001; the
  // contact point is midway through the overlap, q = (0.0355, 0, 0.01).
  // w = (0, 2.5, 0), q - p = (0.0355, 0, 0.009):
  // w x (q - p) = (2.5 * 0.009, 0, -2.5 * 0.0355) = (0.0225, 0, -0.08875);
  // plus v: (0.0325, 0, -0.08675).
  const dem::WallContact k = c.contact({0.034, 0.0, 0.01}, 0.002);
  EXPECT_NEAR(k.gap_m, -0.001, kTol);
  expect_vec(k.wall_velocity_m_s, {0.0325, 0.0, -0.08675});
}

TEST(CylinderWall, RingHalfLength) {
  dem::CylinderWall ring;
  ring.radius_m = 0.035;
  ring.half_length_m = 0.01;
  EXPECT_NEAR(ring.contact({0.03, 0.0, 0.009}, 0.002).gap_m, 0.003, kTol);
  EXPECT_NEAR(ring.contact({0.03, 0.0, -0.009}, 0.002).gap_m, 0.003, kTol);
  // Beyond either end along the axis the ball does not meet the ring.
  EXPECT_EQ(ring.contact({0.03, 0.0, 0.011}, 0.002).gap_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(ring.contact({0.03, 0.0, -0.011}, 0.002).gap_m,
            std::numeric_limits<double>::infinity());
  // An endless cylinder (the default) meets it anywhere along the axis.
  dem::CylinderWall endless;
  endless.radius_m = 0.035;
  EXPECT_NEAR(endless.contact({0.03, 0.0, 100.0}, 0.002).gap_m, 0.003, kTol);
}

TEST(CylinderWall, AdvanceTiltsTheAxisAboutTheSpinAxis) {
  dem::CylinderWall c;
  c.radius_m = 0.035;
  c.spin_axis = {0.0, 1.0, 0.0};
  c.spin_point_m = {0.0, 0.0, -0.01};
  c.spin_rate_rad_s = 2.5;
  c.advance(0.01);
  // Rotation by a = 0.025 rad about +y takes z to (sin a, 0, cos a) (the shear direction is x) and
  // the centre, 0.01 above the spin point, to p + 0.01 (sin a, 0, cos a).
  const double a = 0.025;
  expect_vec(c.axis, {std::sin(a), 0.0, std::cos(a)});
  expect_vec(c.center_m, {0.01 * std::sin(a), 0.0, -0.01 + 0.01 * std::cos(a)});
  expect_vec(c.spin_point_m, {0.0, 0.0, -0.01});
}

TEST(CylinderWall, AdvanceTranslatesCentreAndSpinPoint) {
  dem::CylinderWall c;
  c.center_m = {0.0, 0.0, 0.0};
  c.spin_point_m = {0.0, 0.0, 0.0};
  c.velocity_m_s = {0.002, 0.0, -0.001};
  c.advance(2.0);
  expect_vec(c.center_m, {0.004, 0.0, -0.002});
  expect_vec(c.spin_point_m, {0.004, 0.0, -0.002});
  expect_vec(c.axis, {0.0, 0.0, 1.0});
}

TEST(Wall, DispatchesToItsShape) {
  dem::PlaneWall p;
  p.normal = {0.0, 0.0, 1.0};
  const dem::Wall wall{"floor", p, 1e5, 1e5, 0.3, {}};
  EXPECT_NEAR(wall.contact({0.0, 0.0, 0.004}, 0.001).gap_m, 0.003, kTol);
}

TEST(Wall, DisplacementBound) {
  // A plane moving within itself never comes closer to a ball: only v.n counts.
  dem::PlaneWall p;
  p.normal = {0.0, 0.0, 1.0};
  p.velocity_m_s = {1.0, 0.0, -0.002};
  const dem::Wall plane{"cap", p, 1e5, 1e5, 0.0, {}};
  EXPECT_NEAR(plane.displacement_bound(0.5, {}, 1.0), 0.001, kTol);
  // A spinning cylinder: a point at distance d from the spin point moves by at most |w| d dt, plus
  // the translation.
  dem::CylinderWall c;
  c.velocity_m_s = {0.003, 0.0, 0.004};  // |v| = 0.005
  c.spin_rate_rad_s = -2.0;
  c.spin_point_m = {0.0, 0.0, 0.0};
  const dem::Wall cyl{"lateral", c, 1e5, 1e5, 0.0, {}};
  // origin 0.03 from the spin point, extent 0.01: reach 0.04; (0.005 + 2 * 0.04) * 0.1 = 0.0085.
  EXPECT_NEAR(cyl.displacement_bound(0.1, {0.0, 0.03, 0.0}, 0.01), 0.0085, kTol);
}

}  // namespace
