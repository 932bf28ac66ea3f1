// The force pass keeps each ball's state record (position, radius, velocity, inverse mass, spin)
// as the last pass left it, written as the ball moved, instead of copying every ball again
// (dem::pass::PassState::state_current). These tests compare that carried state with a fresh copy:
// the forces of a step must be those of a pass that starts from the particles themselves, bit for
// bit, both when nothing touched the balls and after the particles were changed from outside.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "dem/pass/force_pass.hpp"
#include "dem/simulation.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;

// A few hundred balls falling into a frictional cylinder onto a floor, with damping and friction,
// so that normal and shear dashpots, spins and walls all carry force.
dem::Simulation make_column() {
  return verification::falling_column(7, 6, 4, 12.0e-3, dem::Damping{0.3, 0.2, 0.0});
}

// Steps until the next step will not rebuild the list (so that the step's pass keeps the order).
void step_to_a_quiet_step(dem::Simulation& sim) {
  const dem::Simulation& view = sim;
  while (view.neighbors().needs_rebuild()) sim.step();
}

// The contact forces at the simulation's current state from a pass with its own, fresh scratch
// (so it copies every ball afresh), on copies of the particles, walls and list.
std::vector<Vec3> fresh_forces(const dem::Simulation& sim) {
  dem::Particles p = sim.particles();
  std::vector<dem::Wall> walls = sim.walls();
  dem::NeighborList nl = sim.neighbors();
  dem::pass::PassState scratch;
  dem::pass::compute_contact_forces(
      {p, sim.materials(), walls, nl, scratch, sim.settings().gravity_m_s2, sim.settings().dt_s});
  return p.force_N;
}

// Index of the first ball whose force differs in any bit, or -1.
long first_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(Vec3)) != 0) return static_cast<long>(i);
  }
  return -1;
}

TEST(StateRecords, CarriedStateGivesTheForcesOfAFreshCopy) {
  verification::ThreadCount count(1);
  dem::Simulation sim = make_column();
  ASSERT_GT(sim.particles().size(), 200u);
  sim.run(400);  // settling: contacts form, shear histories and spins build up
  step_to_a_quiet_step(sim);
  const std::vector<Vec3> expected = fresh_forces(sim);
  sim.step();  // its pass reads the records the previous step left
  const dem::Simulation& view = sim;
  const long at = first_difference(view.particles().force_N, expected);
  EXPECT_EQ(at, -1) << "ball " << at << " of " << expected.size();
  double largest = 0.0;
  for (const Vec3& f : expected) largest = std::max(largest, dem::norm(f));
  EXPECT_GT(largest, 0.0) << "the balls should be in contact";
}

TEST(StateRecords, ChangesMadeThroughParticlesReachTheNextPass) {
  verification::ThreadCount count(1);
  dem::Simulation sim = make_column();
  sim.run(400);
  step_to_a_quiet_step(sim);
  // A change from outside, as the DSS driver's calming makes: velocities and spins altered.
  dem::Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity_m_s[i] = p.velocity_m_s[i] * 0.5 + Vec3{0.01, 0.0, -0.02};
    p.spin_rad_s[i] = Vec3{1.0, -2.0, 3.0};
  }
  const std::vector<Vec3> expected = fresh_forces(sim);
  sim.step();
  const dem::Simulation& view = sim;
  const long at = first_difference(view.particles().force_N, expected);
  EXPECT_EQ(at, -1) << "ball " << at << ": the pass used the state from before the change";
}

// The moving pass writes the balls' state only into its records and leaves the forces in its
// sums; the particle arrays are brought up to date when read
// (dem::pass::PassState::particles_behind). Reading them after every step, or only at the end, must
// give the same state to the bit, and that state must be the last step's
// (ChangesMadeThroughParticlesReachTheNextPass covers writes).
TEST(StateRecords, ParticleArraysReadLateOrEveryStepAgree) {
  verification::ThreadCount count(1);
  dem::Simulation read_late = make_column();
  dem::Simulation read_often = make_column();
  const dem::Simulation& often_view = read_often;
  double moved = 0.0;
  for (int s = 0; s < 300; ++s) {
    read_late.step();
    read_often.step();
    const dem::Particles& p = often_view.particles();  // written out after every step
    moved = std::max(moved, dem::norm(p.velocity_m_s[0]));
  }
  EXPECT_GT(moved, 0.0) << "the balls should be moving";
  const dem::Simulation& late_view = read_late;
  const dem::Particles& a = late_view.particles();
  const dem::Particles& b = often_view.particles();
  EXPECT_EQ(first_difference(a.position_m, b.position_m), -1);
  EXPECT_EQ(first_difference(a.velocity_m_s, b.velocity_m_s), -1);
  EXPECT_EQ(first_difference(a.spin_rad_s, b.spin_rad_s), -1);
  EXPECT_EQ(first_difference(a.force_N, b.force_N), -1);
  EXPECT_EQ(first_difference(a.torque_N_m, b.torque_N_m), -1);
  // The arrays hold the state after the last step, not an older one: across one step more, the
  // velocities change by dt (F/m + g) with the force that step reports, and the positions by dt
  // times the new velocities (no local damping here), to rounding.
  const std::vector<Vec3> x0 = a.position_m, v0 = a.velocity_m_s;
  read_late.step();
  const dem::Particles& c = late_view.particles();
  const double dt = read_late.settings().dt_s;
  const Vec3 g = read_late.settings().gravity_m_s2;
  double worst_v = 0.0, worst_x = 0.0, v_scale = 0.0, x_scale = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3 dv = c.velocity_m_s[i] - v0[i], dx = c.position_m[i] - x0[i];
    worst_v = std::max(worst_v, dem::norm(dv - (c.force_N[i] * c.inv_mass_per_kg[i] + g) * dt));
    worst_x = std::max(worst_x, dem::norm(dx - c.velocity_m_s[i] * dt));
    v_scale = std::max(v_scale, dem::norm(dv));
    x_scale = std::max(x_scale, dem::norm(dx));
  }
  ASSERT_GT(v_scale, 0.0);
  ASSERT_GT(x_scale, 0.0);
  EXPECT_LT(worst_v, 1e-9 * v_scale) << "velocities or forces not those of the last step";
  // Positions of order 1e-2 m change by dx: the rounding of x + dx is about 1e-18 m.
  EXPECT_LT(worst_x, 1e-12 * x_scale + 1e-17)
      << "positions or velocities not those of the last step";
}

}  // namespace
