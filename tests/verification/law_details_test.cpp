// The two details of the linear law where PFC3D 3.1 and LAMMPS differ (dem::LawDetails,
// docs/PHYSICS.md "Law details"), checked on one contact against their definitions, in the SIMD
// lanes against the one-contact form, and through the engine's ball-ball and ball-wall kernels on
// an oblique impact that slides throughout, where the default has an exact answer: with the
// Coulomb limit on the spring force, the tangential impulse is mu times the spring force's
// impulse, which over a whole impact equals the normal impulse (the dashpot's impulse is c times
// the overlap's change, zero from first touch to separation), so |dv_t| = mu |dv_n|. With the
// dashpot in the limit (LAMMPS) the limit is mu |F_n|, and |F_n| > F_n while the damped contact
// pulls at the end of the impact, so the tangential impulse is larger.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/linear_contact_law.hpp"
#include "dem/material.hpp"
#include "dem/pass/lane_records.hpp"
#include "dem/simulation.hpp"
#include "dem/time_step.hpp"
#include "verification_support.hpp"

namespace {

using dem::CoulombNormal;
using dem::LawDetails;
using dem::ShearRotation;
using dem::Vec3;

constexpr double kK = 2.5e5, kMu = 0.2, kMass = 5.6e-6, kDt = 1.0e-7;
const dem::Damping kDamping{0.7, 0.0, 0.0};

dem::PairConstants constants(const LawDetails& law, double mu = kMu) {
  return dem::make_pair_constants(kK, kK, mu, kDamping, law);
}

TEST(LawDetails, CoulombLimitOnTheSpringOrOnTheTotalNormalForce) {
  const Vec3 n{0.0, 0.0, 1.0};
  const double overlap = 1.0e-6, spring = kK * overlap;
  const double c_n = 2.0 * 0.7 * std::sqrt(kK * kMass);
  // Approaching (the dashpot presses) and separating fast (the total force pulls).
  for (const double vn : {0.01, -0.2}) {
    const Vec3 v_rel{10.0, 0.0, vn};  // slides: k_s v_t dt = 0.25 N > mu F_n
    Vec3 shear_pfc{}, shear_lammps{};
    const dem::ContactForce pfc =
        dem::LinearContactLaw::evaluate(constants({}), n, overlap, v_rel, kMass, kDt, shear_pfc);
    const dem::ContactForce lammps = dem::LinearContactLaw::evaluate(
        constants({CoulombNormal::total, ShearRotation::keep_length}), n, overlap, v_rel, kMass,
        kDt, shear_lammps);
    const double total = spring + c_n * vn;
    EXPECT_NEAR(dem::norm(shear_pfc), kMu * spring, 1e-12) << "vn " << vn;
    EXPECT_NEAR(dem::norm(shear_lammps), kMu * std::abs(total), 1e-12) << "vn " << vn;
    // The normal force itself is the same in both.
    EXPECT_DOUBLE_EQ(pfc.on_first_N.z, lammps.on_first_N.z);
    EXPECT_NEAR(pfc.on_first_N.z, -total, 1e-12);
  }
}

TEST(LawDetails, RotatedShearForceKeepsItsLengthOrIsProjected) {
  const double theta = 0.1;
  const Vec3 n{std::sin(theta), 0.0, std::cos(theta)};
  const Vec3 at_rest{};
  for (const ShearRotation rotation : {ShearRotation::keep_length, ShearRotation::project}) {
    Vec3 shear{0.01, 0.0, 0.0};  // stored in the old plane, normal +z
    dem::LinearContactLaw::evaluate(constants({CoulombNormal::spring, rotation}, 10.0), n, 1e-6,
                                    at_rest, kMass, kDt, shear);
    EXPECT_NEAR(dem::dot(shear, n), 0.0, 1e-15) << "in the new plane";
    const double expected = rotation == ShearRotation::keep_length ? 0.01 : 0.01 * std::cos(theta);
    EXPECT_NEAR(dem::norm(shear), expected, 1e-15);
  }
}

// The SIMD form, with each lane's own constants set as the kernels set them, gives each contact
// the one-contact form's numbers bit for bit, whatever its neighbours' details.
TEST(LawDetails, LanesAgreeWithOneContact) {
  dem::LawConstants<dem::Lanes2> c{};
  dem::Vector3<dem::Lanes2> n{}, v_rel{}, shear{};
  dem::Lanes2 overlap{}, sqrt_m{};
  struct One {
    dem::PairConstants pc;
    Vec3 n, v, shear;
    double overlap;
  };
  std::vector<One> ones;
  for (int l = 0; l < dem::pass::kGroup; ++l) {
    const LawDetails law{l % 2 ? CoulombNormal::total : CoulombNormal::spring,
                         l % 3 ? ShearRotation::keep_length : ShearRotation::project};
    const double a = 0.05 * l;
    One o{constants(law), dem::normalized(Vec3{std::sin(a), 0.1, std::cos(a)}),
          Vec3{0.3 - 0.02 * l, 0.01 * l, 0.05 - 0.01 * l}, Vec3{0.002 * (l % 5), 0.001, 0.0},
          (1.0 + l) * 1e-7};
    ones.push_back(o);
    dem::pass::set_lane(c, l, o.pc);
    const int lane = l % dem::kLanes;
    const bool low = l < dem::kLanes;
    auto put = [&](dem::Lanes2& x, double v) { (low ? x.a : x.b)[lane] = v; };
    put(n.x, o.n.x), put(n.y, o.n.y), put(n.z, o.n.z);
    put(v_rel.x, o.v.x), put(v_rel.y, o.v.y), put(v_rel.z, o.v.z);
    put(shear.x, o.shear.x), put(shear.y, o.shear.y), put(shear.z, o.shear.z);
    put(overlap, o.overlap), put(sqrt_m, std::sqrt(kMass));
  }
  const dem::LawResult<dem::Lanes2> f =
      dem::LinearContactLaw::evaluate_lanes(c, n, overlap, v_rel, sqrt_m, kDt, shear);
  for (int l = 0; l < dem::pass::kGroup; ++l) {
    const int lane = l % dem::kLanes;
    const bool low = l < dem::kLanes;
    auto get = [&](const dem::Lanes2& x) { return (low ? x.a : x.b)[lane]; };
    Vec3 s = ones[l].shear;
    const dem::ContactForce one = dem::LinearContactLaw::evaluate(
        ones[l].pc, ones[l].n, ones[l].overlap, ones[l].v, kMass, kDt, s);
    // Equal to rounding: the compiler may fuse multiplies and adds differently in the scalar and
    // the vector code; a lane that took another lane's details would differ in the third digit.
    const double tol = 1e-12 * (dem::norm(one.on_first_N) + dem::norm(s));
    EXPECT_NEAR(get(f.on_first_N.x), one.on_first_N.x, tol) << "lane " << l;
    EXPECT_NEAR(get(f.on_first_N.z), one.on_first_N.z, tol) << "lane " << l;
    EXPECT_NEAR(get(shear.x), s.x, tol) << "lane " << l;
    EXPECT_NEAR(get(shear.z), s.z, tol) << "lane " << l;
  }
}

struct Impact {
  double dv_n, dv_t;  // the moving ball's change of velocity along and across the mean normal
  double turn_rad;    // the angle between the first and the last normal
};

// A ball (radius 1 mm) at 0.1 m/s down and 0.3 m/s along x onto a plane wall or onto a ball at
// rest, friction 0.2, normal dashpot 0.7, from first touch until it has left the contact. Between
// two balls the normal turns by ~3e-3 rad as they slide past each other: the velocity change is
// split along the mean of the first and last normals, which is exact only to about that angle
// times the normal impulse (the force peaks early in a damped impact, not at the mean normal).
Impact oblique_impact(bool onto_wall, const LawDetails& law) {
  verification::ThreadCount threads(1);
  constexpr double r = 1.0e-3, density = 2670.0, k = 5.0e5;
  const Vec3 v0{0.3, 0.0, -0.1};
  dem::Particles p;
  p.add(1, {0.0, 0.0, r + 1e-6}, r, density, 0, v0);
  std::vector<dem::Wall> walls;
  if (onto_wall) {
    walls.push_back(verification::plane_wall("floor", {}, {0.0, 0.0, 1.0}, k, kMu));
  } else {
    p.add(2, {0.0, 0.0, -r}, r, density, 0, {});
  }
  dem::MaterialTable mt({verification::ball_material(density, k, kMu)}, kDamping, law);
  dem::SimulationSettings settings;
  // The dashpot's impulse is c times the overlap's change from the first step in contact, whose
  // overlap is up to v dt: 1 % of the normal impulse at 0.02 of the critical step, 0.1 % at 0.002.
  settings.dt_s = 0.002 * dem::critical_time_step(p, mt, walls).dt_s;
  dem::Simulation sim(std::move(p), std::move(mt), std::move(walls), settings);
  const auto normal = [&] {
    const dem::Particles& q = sim.particles();
    return onto_wall ? Vec3{0.0, 0.0, 1.0} : dem::normalized(q.position_m[0] - q.position_m[1]);
  };
  const auto gap = [&] {
    const dem::Particles& q = sim.particles();
    return onto_wall ? q.position_m[0].z - r : dem::norm(q.position_m[0] - q.position_m[1]) - 2 * r;
  };
  while (gap() > 0.0) sim.step();
  const Vec3 n_first = normal();
  while (gap() <= 0.0) sim.step();
  const Vec3 n_last = normal();
  const Vec3 n = dem::normalized(n_first + n_last);
  const Vec3 dv = sim.particles().velocity_m_s[0] - v0;
  return {dem::dot(dv, n), dem::norm(dv - n * dem::dot(dv, n)),
          std::acos(std::min(1.0, dem::dot(n_first, n_last)))};
}

TEST(LawDetails, ObliqueImpactTangentialImpulse) {
  for (const bool onto_wall : {true, false}) {
    const Impact pfc = oblique_impact(onto_wall, {});
    const Impact explicit_pfc =
        oblique_impact(onto_wall, {CoulombNormal::spring, ShearRotation::keep_length});
    const Impact lammps =
        oblique_impact(onto_wall, {CoulombNormal::total, ShearRotation::keep_length});
    const char* what = onto_wall ? "ball on a wall" : "ball on a ball";
    std::printf("%s: dv_n %.6f m/s, dv_t spring %.6f, total %.6f\n", what, pfc.dv_n, pfc.dv_t,
                lammps.dv_t);
    ASSERT_GT(pfc.dv_n, 0.05) << what << ": the ball must have bounced";
    // The default is PFC's, bit for bit.
    EXPECT_EQ(pfc.dv_t, explicit_pfc.dv_t) << what;
    EXPECT_EQ(pfc.dv_n, explicit_pfc.dv_n) << what;
    // Sliding throughout: the spring force's impulse is the normal impulse, to the time step's
    // 0.1 % and, between balls, the normal's turn (turn_rad dv_n in dv_t).
    const double tolerance = 2e-3 * kMu * pfc.dv_n + pfc.turn_rad * pfc.dv_n;
    EXPECT_NEAR(pfc.dv_t, kMu * pfc.dv_n, tolerance) << what;
    // The dashpot in the limit: the same normal impulse, a larger tangential one.
    EXPECT_NEAR(lammps.dv_n, pfc.dv_n, 2e-3 * pfc.dv_n + pfc.turn_rad * pfc.dv_n) << what;
    EXPECT_GT(lammps.dv_t, 1.1 * kMu * lammps.dv_n) << what;
  }
}

}  // namespace
