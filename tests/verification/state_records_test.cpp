// The force pass keeps each ball's state record (position, radius, velocity, inverse mass, spin)
// as the last pass left it, written as the ball moved, instead of copying every ball again
// (ForceScratch::state_current). These tests compare that carried state with a fresh copy: the
// forces of a step must be those of a pass that starts from the particles themselves, bit for bit,
// both when nothing touched the balls and after the particles were changed from outside.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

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
  dem::ForceScratch scratch;
  dem::compute_contact_forces(p, sim.materials(), walls, nl, sim.settings().dt_s, scratch);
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

}  // namespace
