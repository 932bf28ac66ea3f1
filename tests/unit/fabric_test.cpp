// The direction of a tensor's major principal axis in x-z and the strong-contact fabric
// (dss/fabric.hpp) on hand-built tensors and contact sets whose answers are known: the angle from
// +z, positive toward -x, in (-90, 90] degrees; and such a direction interpolated at a strain
// (dss/summary.hpp, summary.json's *_angle_at_5pct_deg).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dss/fabric.hpp"
#include "dss/summary.hpp"

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double angle_deg(double a_xx, double a_zz, double a_xz) {
  return dss::principal_angle_rad(a_xx, a_zz, a_xz) * kDeg;
}

// The unit vector in x-z at `deg` from +z toward -x.
dem::Vec3 tilted(double deg) {
  const double t = deg / kDeg;
  return {-std::sin(t), 0.0, std::cos(t)};
}

TEST(PrincipalAngle, AxesAndRange) {
  EXPECT_DOUBLE_EQ(angle_deg(70.0, 100.0, 0.0), 0.0) << "major along z";
  EXPECT_DOUBLE_EQ(angle_deg(0.0, 0.0, 0.0), 0.0) << "no tensor: 0";
  // Major along x is +90, never -90, whichever sign the zero shear component has.
  EXPECT_DOUBLE_EQ(angle_deg(100.0, 70.0, 0.0), 90.0);
  EXPECT_DOUBLE_EQ(angle_deg(100.0, 70.0, -0.0), 90.0);
  // Equal normal components: the major axis is a diagonal, toward -x when a_xz < 0.
  EXPECT_NEAR(angle_deg(80.0, 80.0, -10.0), 45.0, 1e-12);
  EXPECT_NEAR(angle_deg(80.0, 80.0, 10.0), -45.0, 1e-12);
}

TEST(PrincipalAngle, RecoversTheAxesOfARotatedTensor) {
  // A = l1 n n^T + l2 m m^T, n at theta from +z toward -x, m perpendicular, l1 > l2.
  for (double theta : {-80.0, -30.0, -5.0, 0.0, 12.5, 30.0, 60.0, 89.0, 90.0}) {
    const dem::Vec3 n = tilted(theta), m = tilted(theta + 90.0);
    const double l1 = 120.0, l2 = 45.0;
    const double a_xx = l1 * n.x * n.x + l2 * m.x * m.x, a_zz = l1 * n.z * n.z + l2 * m.z * m.z,
                 a_xz = l1 * n.x * n.z + l2 * m.x * m.z;
    EXPECT_NEAR(angle_deg(a_xx, a_zz, a_xz), theta, 1e-9) << theta;
  }
}

TEST(PrincipalAngle, ShearingInPlusXGivesAPositiveStressAngle) {
  // Under +x shear the sphere's compression-positive sigma_xz is negative (the caps' tau_xz is
  // positive): K5e5-F0.2-100-D-M at half size reads sigma_xx 82, sigma_zz 64, sigma_xz -10 kPa at
  // 2 % of strain, the major compression 66 degrees toward -x.
  EXPECT_NEAR(angle_deg(82.1238, 64.2715, -10.2098), 65.58, 0.01);
  EXPECT_GT(angle_deg(70.0, 100.0, -15.0), 0.0);
}

TEST(StrongFabric, ContactsAlongZGiveZero) {
  std::vector<dss::FabricContact> c;
  for (int k = 0; k < 6; ++k) c.push_back({{0.0, 0.0, k % 2 ? 1.0 : -1.0}, 1.0 + k});
  const dss::StrongFabric f = dss::strong_contact_fabric(c);
  EXPECT_EQ(f.contacts, 6u);
  EXPECT_DOUBLE_EQ(f.mean_normal_force_N, 3.5);
  EXPECT_EQ(f.strong, 3u);  // 4, 5 and 6 N
  EXPECT_DOUBLE_EQ(f.tensor[2][2], 1.0);
  EXPECT_DOUBLE_EQ(f.tensor[0][0], 0.0);
  EXPECT_DOUBLE_EQ(f.angle_rad(), 0.0);
}

TEST(StrongFabric, ATiltedSetGivesItsTilt) {
  // Strong contacts at 30 degrees, either sense and spread about the x-z plane (a y component
  // leaves the x-z direction alone): 30.
  std::vector<dss::FabricContact> c;
  const dem::Vec3 n = tilted(30.0);
  for (double y : {0.0, 0.3, -0.3}) {
    const double s = std::sqrt(1.0 - y * y);
    c.push_back({{s * n.x, y, s * n.z}, 10.0});
    c.push_back({{-s * n.x, -y, -s * n.z}, 10.0});
  }
  c.push_back({{1.0, 0.0, 0.0}, 1.0});  // weak: below the mean
  const dss::StrongFabric f = dss::strong_contact_fabric(c);
  EXPECT_EQ(f.strong, 6u);
  EXPECT_NEAR(f.tensor[0][0] + f.tensor[1][1] + f.tensor[2][2], 1.0, 1e-12) << "unit normals";
  EXPECT_NEAR(f.angle_rad() * kDeg, 30.0, 1e-9);
  // Mirrored in z, the tilt is -30.
  for (dss::FabricContact& k : c) k.normal.x = -k.normal.x;
  EXPECT_NEAR(dss::strong_contact_fabric(c).angle_rad() * kDeg, -30.0, 1e-9);
}

TEST(StrongFabric, WeakContactsAreIgnored) {
  // Four strong contacts at 30 degrees and many weak ones along x: the weak ones outnumber the
  // strong ones (the fabric of all contacts would be near horizontal) but are below the mean.
  std::vector<dss::FabricContact> c;
  for (int k = 0; k < 4; ++k) c.push_back({tilted(30.0), 50.0});
  for (int k = 0; k < 20; ++k) c.push_back({{1.0, 0.0, 0.0}, 2.0 + 0.1 * k});
  const dss::StrongFabric f = dss::strong_contact_fabric(c);
  EXPECT_EQ(f.contacts, 24u);
  EXPECT_EQ(f.strong, 4u);
  EXPECT_NEAR(f.angle_rad() * kDeg, 30.0, 1e-9);
  EXPECT_TRUE(f.is_strong(50.0));
  EXPECT_FALSE(f.is_strong(f.mean_normal_force_N)) << "strictly above the mean";
}

TEST(StrongFabric, NoStrongContactGivesAZeroTensor) {
  // Equal forces: none exceeds the mean. No contact at all: nothing either.
  const std::vector<dss::FabricContact> equal = {{tilted(30.0), 5.0}, {tilted(-60.0), 5.0}};
  const dss::StrongFabric f = dss::strong_contact_fabric(equal);
  EXPECT_EQ(f.strong, 0u);
  EXPECT_DOUBLE_EQ(f.tensor[0][0] + f.tensor[2][2], 0.0);
  EXPECT_DOUBLE_EQ(f.angle_rad(), 0.0);
  const dss::StrongFabric none = dss::strong_contact_fabric({});
  EXPECT_EQ(none.contacts, 0u);
  EXPECT_DOUBLE_EQ(none.mean_normal_force_N, 0.0);
  EXPECT_DOUBLE_EQ(none.angle_rad(), 0.0);
}

std::vector<dss::Sample> two_shear_samples(double deg_at_4pct, double deg_at_6pct) {
  std::vector<dss::Sample> s(3);
  s[0].stage = dss::Stage::consolidate;  // not a shear sample: never interpolated from
  s[0].sigma1_angle_rad = 1.0;
  s[1].stage = s[2].stage = dss::Stage::shear;
  s[1].gamma = 0.04;
  s[2].gamma = 0.06;
  s[1].sigma1_angle_rad = deg_at_4pct / kDeg;
  s[2].sigma1_angle_rad = deg_at_6pct / kDeg;
  return s;
}

double axis_deg(const std::vector<dss::Sample>& s, double gamma) {
  return dss::axis_at_gamma(s, gamma, &dss::Sample::sigma1_angle_rad).value() * kDeg;
}

TEST(AxisAtGamma, InterpolatesTheShortWayRound) {
  const std::vector<dss::Sample> plain = two_shear_samples(10.0, 20.0);
  EXPECT_NEAR(axis_deg(plain, 0.05), 15.0, 1e-12);
  EXPECT_NEAR(axis_deg(plain, 0.04), 10.0, 1e-12);
  // 89 and -89 degrees are 2 degrees apart, across the horizontal.
  const std::vector<dss::Sample> across = two_shear_samples(89.0, -89.0);
  EXPECT_NEAR(axis_deg(across, 0.05), 90.0, 1e-12);
  EXPECT_NEAR(axis_deg(across, 0.045), 89.5, 1e-12);
  EXPECT_NEAR(axis_deg(across, 0.055), -89.5, 1e-12);
  EXPECT_NEAR(axis_deg(two_shear_samples(-89.0, 89.0), 0.055), 89.5, 1e-12);
  // Past the last sample: nothing.
  EXPECT_FALSE(dss::axis_at_gamma(plain, 0.07, &dss::Sample::sigma1_angle_rad));
}

}  // namespace
