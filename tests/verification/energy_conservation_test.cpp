// Without damping or friction the linear contact law is conservative: the normal spring is a
// potential force (k_n delta^2 / 2 per contact) and, with mu = 0, the shear spring stays zero. The
// total energy of an elastic assembly must then be conserved by the central-difference scheme up to
// its bounded O((w dt)^2) fluctuation. The kinetic part pairs with the positions at t only when
// taken at the full step, v(t) = (v(t - dt/2) + v(t + dt/2)) / 2
// (dem::kinetic_energy_at_full_step).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "dem/diagnostics.hpp"
#include "dem/simulation.hpp"
#include "dem/time_step.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;

TEST(EnergyConservation, ElasticAssemblyBetweenWalls) {
  constexpr double radius = 1.0e-3, density = 2670.0, stiffness = 5.0e5;
  constexpr int per_side = 6;  // 216 balls on a touching cubic lattice: a dense, colliding gas
  constexpr double spacing = 2.0 * radius;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  dem::Particles p;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k) {
        const Vec3 x{(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing};
        // Random velocities of up to 1 m/s per component; slightly varied radii avoid a lattice
        // where every pair collides in phase.
        const Vec3 v{unit(rng), unit(rng), unit(rng)};
        p.add(static_cast<std::int64_t>(p.size()), x, radius * (0.98 + 0.01 * unit(rng)), density,
              0, v);
      }
    }
  }
  const double box = per_side * spacing;
  std::vector<dem::Wall> walls;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n;
    (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = 1.0;
    walls.push_back(verification::plane_wall("low", {}, n, stiffness, 0.0));
    walls.push_back(verification::plane_wall("high", n * box, -n, stiffness, 0.0));
  }
  dem::MaterialTable mt({verification::ball_material(density, stiffness, 0.0)}, dem::Damping{});
  const double dt_crit = dem::critical_time_step(p, mt, walls).dt_s;
  dem::SimulationSettings settings;
  // dt = dt_c / 50 keeps w_n dt ~ 0.02 for ball-ball contacts, so the scheme's energy fluctuation
  // (w dt)^2 / 4 of a contact's energy stays far below the 1e-4 tolerance.
  settings.dt_s = dt_crit / 50.0;
  dem::Simulation sim(std::move(p), std::move(mt), std::move(walls), settings);

  verification::ThreadCount threads(1);  // small: see tests/verification/CMakeLists.txt
  struct Sample {
    double total_J, elastic_J;
  };
  // One step, returning the energy at its start time t. The elastic part needs the contacts at t,
  // the kinetic part the half-step velocities on both sides of t; a due neighbour rebuild is made
  // first so that no touching pair is missing from the list.
  auto step_with_energy = [&sim] {
    if (sim.neighbors().needs_rebuild()) sim.neighbors().rebuild(sim.particles(), sim.walls());
    const std::vector<Vec3> v0 = sim.particles().velocity_m_s, w0 = sim.particles().spin_rad_s;
    const double elastic = dem::energies(sim).elastic_J;
    sim.step();
    return Sample{elastic + dem::kinetic_energy_at_full_step(sim.particles(), v0, w0), elastic};
  };

  constexpr int steps = 100000, sample_every = 250;
  const double e0 = step_with_energy().total_J;
  double worst = 0.0, max_elastic_fraction = 0.0;
  for (int s = 1; s < steps; ++s) {
    if (s % sample_every != 0) {
      sim.step();
      continue;
    }
    const Sample e = step_with_energy();
    worst = std::max(worst, std::abs(e.total_J - e0) / e0);
    max_elastic_fraction = std::max(max_elastic_fraction, e.elastic_J / e.total_J);
  }
  const dem::ContactCounts contacts = dem::contact_counts(sim);
  std::printf(
      "energy: E0 = %.9g J, worst relative drift %.3g over %d steps, dt = dt_c/50 = %.3g s, "
      "elastic share up to %.3g, %zu ball-ball contacts at the end, %zu rebuilds\n",
      e0, worst, steps, sim.settings().dt_s, max_elastic_fraction, contacts.ball_ball,
      sim.neighbors().rebuild_count());
  // The assembly must really be dense and colliding, or the check says nothing.
  EXPECT_GT(max_elastic_fraction, 1e-3) << "too few contacts to test the contact energy";
  EXPECT_GT(sim.neighbors().rebuild_count(), 10u) << "the balls hardly moved";
  // Tolerance from the task statement: relative drift below 1e-4 over 1e5 steps.
  EXPECT_LT(worst, 1e-4) << "total energy (kinetic at full step + elastic) drifted by " << worst
                         << " of its initial value " << e0 << " J (tolerance 1e-4)";
}

}  // namespace
