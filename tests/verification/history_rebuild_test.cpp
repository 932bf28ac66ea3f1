// Contact history (the incremental shear spring force) lives beside the neighbour list and is
// re-matched by stable tag whenever the list is rebuilt and the balls re-sorted
// (docs/ARCHITECTURE.md). If it is carried over correctly, a rebuild changes nothing but the order
// of summation: a step taken after a forced rebuild and the same step taken without one must give
// the same forces to round-off. A lost or mis-signed history would make them differ by the size of
// the shear forces themselves (of order mu F_n).
//
// The comparison is made one step at a time, from the state of a run that rebuilds on its
// displacement trigger, at every step of it. (Two whole runs side by side, one rebuilt every
// step, are no test of this: in a frictional packing the round-off of the summation order grows
// from step to step as contacts switch between sticking and sliding. Measured on this packing
// over 150 steps: changing the wall stiffness by 1 to 8 units in the last place moved the two runs'
// worst force difference between 3e-15 and 1.3e-11 of the largest force.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "dem/contacts.hpp"
#include "dem/simulation.hpp"
#include "dem/time_step.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;

// A frictional packing compressed and sheared between a floor and a moving lid: the balls start on
// a lattice closer than their diameters (so every neighbour pair is loaded) with random velocities
// and spins, and the lid moves down and along x with friction, so ball-ball and ball-wall shear
// springs are loaded from the first steps and keep changing.
dem::Simulation make_sheared_packing() {
  constexpr double density = 2670.0, stiffness = 5.0e5, radius = 1.0e-3;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  dem::Particles p;
  const double spacing = 1.998 * radius;
  constexpr int nx = 8, ny = 8, nz = 5;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        p.add(static_cast<std::int64_t>(p.size()),
              {(i + 0.5) * spacing, (j + 0.5) * spacing, radius + k * spacing},
              radius * (1.0 + 0.002 * unit(rng)), density, 0,
              {0.5 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)});
        p.spin_rad_s.back() = {500.0 * unit(rng), 500.0 * unit(rng), 500.0 * unit(rng)};
      }
    }
  }
  const double lid_z = radius + (nz - 1) * spacing + 0.998 * radius;
  std::vector<dem::Wall> walls = {
      verification::plane_wall("floor", {}, {0.0, 0.0, 1.0}, stiffness, 0.6),
      verification::plane_wall("lid", {0.0, 0.0, lid_z}, {0.0, 0.0, -1.0}, stiffness, 0.6,
                               {1.0, 0.0, -0.05})};
  dem::MaterialTable mt({verification::ball_material(density, stiffness, 0.5)},
                        dem::Damping{0.2, 0.2, 0.0});
  dem::SimulationSettings s;
  s.dt_s = 0.2 * dem::critical_time_step(p, mt, walls).dt_s;
  // A thin skin (5 % of a radius) makes the displacement trigger fire every few tens of steps, so
  // a short run holds several rebuilds with loaded springs.
  s.skin_m = 0.05 * radius;
  return dem::Simulation(std::move(p), std::move(mt), std::move(walls), s);
}

struct Snapshot {
  std::vector<Vec3> force;                                        // by tag
  std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> shear;  // by (lower tag, higher tag)
  double max_force = 0.0, max_shear = 0.0;
};

// The resultant force of every ball and the shear force of every contact on its lower-tag ball.
Snapshot snapshot(const dem::Simulation& sim) {
  Snapshot out;
  const dem::Particles& p = sim.particles();
  out.force.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.force[p.tag[i]] = p.force_N[i];
    out.max_force = std::max(out.max_force, dem::norm(p.force_N[i]));
  }
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    const Vec3 shear = c.force_on_i_N + c.normal * (c.normal_stiffness_N_per_m * c.overlap_m);
    const std::uint32_t a = p.tag[c.i], b = p.tag[c.j];
    out.shear[{std::min(a, b), std::max(a, b)}] = a < b ? shear : -shear;
    out.max_shear = std::max(out.max_shear, dem::norm(shear));
  });
  return out;
}

TEST(HistoryAcrossRebuilds, AForcedRebuildChangesTheNextStepOnlyByRoundOff) {
  constexpr int steps = 150;
  dem::Simulation sim = make_sheared_packing();
  // Tolerance from the task statement: 1e-12 relative, taken against the largest force of each
  // kind (a ball's resultant can be near zero, which makes a per-ball ratio meaningless).
  constexpr double tolerance = 1e-12;
  double worst_force = 0.0, worst_shear = 0.0;  // relative to the step's largest
  double max_shear_seen = 0.0, max_force_seen = 0.0;
  for (int s = 0; s < steps; ++s) {
    dem::Simulation rebuilt = sim;
    rebuilt.neighbors().invalidate();
    const std::size_t builds = std::as_const(rebuilt).neighbors().rebuild_count();
    rebuilt.step();
    ASSERT_EQ(std::as_const(rebuilt).neighbors().rebuild_count(), builds + 1) << "step " << s;
    sim.step();

    const Snapshot every = snapshot(rebuilt), trigger = snapshot(sim);
    max_force_seen = std::max(max_force_seen, every.max_force);
    max_shear_seen = std::max(max_shear_seen, every.max_shear);
    double force = 0.0;
    for (std::size_t t = 0; t < every.force.size(); ++t) {
      force = std::max(force, dem::norm(every.force[t] - trigger.force[t]));
    }
    ASSERT_LE(force, tolerance * every.max_force)
        << "step " << s << ": ball forces differ by " << force << " N, max |F| " << every.max_force
        << " N";
    ASSERT_EQ(every.shear.size(), trigger.shear.size())
        << "step " << s << ": not the same contacts";
    double shear = 0.0;
    for (const auto& [pair, value] : every.shear) {
      const auto other = trigger.shear.find(pair);
      ASSERT_NE(other, trigger.shear.end())
          << "step " << s << ": contact " << pair.first << "-" << pair.second;
      shear = std::max(shear, dem::norm(value - other->second));
    }
    ASSERT_LE(shear, tolerance * every.max_shear)
        << "step " << s << ": shear histories differ by " << shear << " N, max |F_s| "
        << every.max_shear << " N";
    worst_force = std::max(worst_force, force / every.max_force);
    if (every.max_shear > 0.0) worst_shear = std::max(worst_shear, shear / every.max_shear);
  }
  const std::size_t rebuilds = std::as_const(sim).neighbors().rebuild_count();
  std::printf(
      "history: %d forced rebuilds, %zu on the trigger; max |F| %.4g N, max |F_s| %.4g N; worst "
      "force difference %.3g of max |F|, worst shear difference %.3g of max |F_s|\n",
      steps, rebuilds, max_force_seen, max_shear_seen, worst_force, worst_shear);
  // The run must itself rebuild a few times, each time carrying loaded shear springs over, and
  // the springs must be loaded.
  EXPECT_GE(rebuilds, 3u);
  EXPECT_GT(max_shear_seen, 0.05 * max_force_seen) << "the shear springs are hardly loaded";
}

}  // namespace
