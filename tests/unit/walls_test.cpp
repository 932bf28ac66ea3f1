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
  c.axis = {std::sin(theta), 0.0, std::cos(theta)};  // docs/PHYSICS.md: (sin t, 0, cos t)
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

// A stack of 4 rings of radius 35 mm over z in [-10, 10] mm: each ring 5 mm high.
dem::RingStackWall four_rings(double shear) {
  dem::RingStackWall s;
  s.radius_m = 0.035;
  s.z_bottom_m = -0.010;
  s.z_top_m = 0.010;
  s.count = 4;
  s.shear = shear;
  return s;
}

TEST(RingStackWall, AlignedStackIsTheSmoothCylinder) {
  const dem::RingStackWall stack = four_rings(0.0);
  dem::CylinderWall cyl;
  cyl.radius_m = 0.035;
  // Anywhere, joints included (z = 0 and +-5 mm), the nearest ring solid is the inner face: one
  // contact, the cylinder's gap and normal, never a second one at the joint's corner.
  for (double z : {-0.0099, -0.005, -0.0049, 0.0, 0.0001, 0.0051, 0.0099}) {
    const Vec3 x{0.0339 * std::cos(0.3), 0.0339 * std::sin(0.3), z};
    const dem::WallContact a = stack.contact(x, 0.001), b = cyl.contact(x, 0.001);
    EXPECT_NEAR(a.gap_m, b.gap_m, 1e-15) << z;
    expect_vec(a.normal, b.normal, 1e-15);
  }
}

TEST(RingStackWall, RingsOffsetWithTheirHeight) {
  // shear 0.1: ring k (mid-heights -7.5, -2.5, 2.5, 7.5 mm) is centred at x = 0.1 z_k.
  const dem::RingStackWall stack = four_rings(0.1);
  EXPECT_NEAR(stack.ring_offset_x_m(0), -0.00075, kTol);
  EXPECT_NEAR(stack.ring_offset_x_m(3), 0.00075, kTol);
  // A ball in the middle of ring 2 (z = 2.5 mm) at x = 0.033 (y = 0): its ring's centre is at
  // x = 0.00025, so the face is 0.035 - 0.03275 = 2.25 mm away; gap 1.25 mm for r = 1 mm.
  const dem::WallContact c = stack.contact({0.033, 0.0, 0.0025}, 0.001);
  EXPECT_NEAR(c.gap_m, 0.00125, 1e-14);
  expect_vec(c.normal, {1.0, 0.0, 0.0}, 1e-14);
}

TEST(RingStackWall, CornerOfAProtrudingRing) {
  // shear 0.4: ring 1 (z in [-5, 0] mm) is centred at x = -1 mm, ring 2 (z in [0, 5]) at +1 mm.
  // On the +x side ring 1's face (x = 34 mm) stands 2 mm inside ring 2's (36 mm). A ball of
  // radius 1 mm at x = 33.5 mm, z = 0.5 mm (in ring 2's band, 2.5 mm from its face) is 0.5 mm
  // from ring 1's face radially and 0.5 mm above its top: the corner, sqrt(0.5) mm away, is
  // nearest.
  const dem::RingStackWall stack = four_rings(0.4);
  const dem::WallContact c = stack.contact({0.0335, 0.0, 0.0005}, 0.001);
  EXPECT_NEAR(c.gap_m, std::sqrt(2.0) * 0.0005 - 0.001, 1e-14);
  expect_vec(c.normal, {std::sqrt(0.5), 0.0, -std::sqrt(0.5)}, 1e-12);
  // On the -x side ring 1 is recessed: the mirrored ball meets ring 2's face (x = -34 mm) only.
  const dem::WallContact f = stack.contact({-0.0335, 0.0, 0.0005}, 0.001);
  EXPECT_NEAR(f.gap_m, 0.0005 - 0.001, 1e-14);
  expect_vec(f.normal, {-1.0, 0.0, 0.0}, 1e-14);
}

TEST(RingStackWall, LedgeStraightBelowAndVelocity) {
  // shear 0.4 again: a ball at x = 34.5 mm, z = 0.8 mm is in ring 2's band (face 1.5 mm away) and
  // horizontally beyond ring 1's face (34 mm), so ring 1's top (z = 0) is straight below it.
  dem::RingStackWall stack = four_rings(0.4);
  stack.shear_rate_per_s = 2.0;
  stack.z_bottom_velocity_m_s = -0.001;
  stack.z_top_velocity_m_s = 0.001;
  const dem::WallContact c = stack.contact({0.0345, 0.0, 0.0008}, 0.001);
  EXPECT_NEAR(c.gap_m, 0.0008 - 0.001, 1e-14);
  expect_vec(c.normal, {0.0, 0.0, -1.0});
  // Ring 1 (mid-height -2.5 mm, 1.5 of 4 rings up) moves vertically at -0.001 + 0.375 * 0.002 =
  // -0.00025 m/s and in x at 2 * (-0.0025) + 0.4 * (-0.00025) = -0.0051 m/s.
  expect_vec(c.wall_velocity_m_s, {-0.0051, 0.0, -0.00025}, 1e-15);
  // advance(): the ends and the shear move on.
  stack.advance(0.01);
  EXPECT_NEAR(stack.z_bottom_m, -0.01001, kTol);
  EXPECT_NEAR(stack.z_top_m, 0.01001, kTol);
  EXPECT_NEAR(stack.shear, 0.42, 1e-15);
  // Displacement bound: |2| * 0.01001 + 1.42 * 0.001 per second.
  const dem::Wall w{"rings", stack, 1e5, 1e5, 0.0, {}};
  EXPECT_NEAR(w.displacement_bound(0.1, {}, 1.0), (2.0 * 0.01001 + 1.42 * 0.001) * 0.1, 1e-15);
}

}  // namespace
