// Static equilibrium of a settled column: balls dropped into a frictionless cylinder onto a floor,
// damped to rest. At rest the net force on every ball vanishes, so summing Newton's law over all
// balls, the walls' reactions balance the total weight; with a frictionless cylinder (normal forces
// are horizontal) and a lid the balls never reach, the floor alone carries it:
//   -F_floor,z = sum m g,   F_floor the force the balls exert on the floor (Wall::load.force_N).
// A frictional cylinder would carry part of the weight by wall friction (Janssen), so it is off.
#include <gtest/gtest.h>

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

TEST(StaticColumn, FloorCarriesTheWeight) {
  constexpr double density = 2670.0, stiffness = 1.0e3, g = 9.81;
  constexpr double cylinder_radius = 5.0e-3, spacing = 2.05e-3;
  constexpr int layers = 15;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.8e-3, 0.9e-3), jitter(-0.1e-3, 0.1e-3);
  dem::Particles p;
  for (int layer = 0; layer < layers; ++layer) {
    for (int i = -2; i < 2; ++i) {
      for (int j = -2; j < 2; ++j) {
        const double x = (i + 0.5) * spacing, y = (j + 0.5) * spacing;
        if (std::hypot(x, y) > 3.5e-3) continue;  // 12 sites per layer inside the cylinder
        p.add(static_cast<std::int64_t>(p.size()),
              {x + jitter(rng), y + jitter(rng), 1.0e-3 + layer * spacing}, radius(rng), density,
              0);
      }
    }
  }
  const double lid_z = 1.0e-3 + layers * spacing + 5.0e-3;
  std::vector<dem::Wall> walls = {
      verification::plane_wall("floor", {}, {0.0, 0.0, 1.0}, stiffness, 0.3),
      verification::plane_wall("lid", {0.0, 0.0, lid_z}, {0.0, 0.0, -1.0}, stiffness, 0.3),
      verification::z_cylinder_wall("lateral", {}, cylinder_radius, stiffness, 0.0)};
  dem::MaterialTable mt({verification::ball_material(density, stiffness, 0.3)},
                        dem::Damping{0.7, 0.7, 0.0});
  dem::SimulationSettings settings;
  // Well below the single-contact limit: a ball in a packing has several contacts, so the
  // assembly's fastest mode is faster than one contact's (by up to sqrt(Z) for Z contacts, and with
  // it the damping ratio, which lowers the bound further at beta = 0.7).
  settings.dt_s = 0.15 * dem::critical_time_step(p, mt, walls).dt_s;
  settings.gravity_m_s2 = {0.0, 0.0, -g};
  double weight = 0.0;
  for (double m : p.mass_kg) weight += m * g;
  dem::Simulation sim(std::move(p), std::move(mt), std::move(walls), settings);

  verification::ThreadCount threads(1);  // small: see tests/verification/CMakeLists.txt
  // Damp to rest: run until PFC's unbalanced force ratio is below 1e-4 (at most 0.5 s of time).
  double ratio = 1.0;
  const auto max_steps = static_cast<std::int64_t>(0.5 / sim.settings().dt_s);
  while (sim.step_count() < max_steps) {
    sim.run(1000);
    ratio = dem::unbalanced_force_ratio(sim);
    if (sim.time_s() > 0.05 && ratio < 1e-4) break;
  }
  const double floor_load = -sim.walls()[0].load.force_N.z;
  std::printf(
      "column: %zu balls, weight %.8g N, floor load %.8g N (ratio %.6f), lid %.3g N, lateral "
      "z %.3g N, unbalanced ratio %.3g after %.3f s\n",
      sim.particles().size(), weight, floor_load, floor_load / weight,
      sim.walls()[1].load.force_N.z, sim.walls()[2].load.force_N.z, ratio, sim.time_s());
  EXPECT_LT(ratio, 1e-4) << "the column did not come to rest";
  EXPECT_EQ(sim.walls()[1].load.contacts, 0) << "the balls reached the lid";
  // Tolerance from the task statement: 0.5 %.
  EXPECT_NEAR(floor_load / weight, 1.0, 0.005)
      << "floor load " << floor_load << " N vs total weight " << weight << " N (tolerance 0.5 %)";
}

}  // namespace
