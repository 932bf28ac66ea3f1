// PFC's local damping, F <- F - alpha |F| sign(v) per degree of freedom, on a linear spring.
// A ball is pressed between two parallel planes (gravity off), both contacts stay closed, so its
// vertical displacement u from the mid position feels F = -K u with K = 2 k_n. Moving away from
// equilibrium F opposes v and the damped force is (1 + alpha) F; moving back F and v agree and it
// is (1 - alpha) F. Each quarter cycle is then an undamped spring of stiffness K(1 +- alpha), which
// conserves its own energy:
//   outward, speed s at u = 0 to amplitude a:   m s^2 = K (1 + alpha) a^2
//   inward,  amplitude a to speed s' at u = 0:  m s'^2 = K (1 - alpha) a^2
// so from one extreme to the next (half a cycle) the strain energy K a^2 / 2 falls by exactly
//   E_{n+1} / E_n = (1 - alpha) / (1 + alpha),   a_{n+1} / a_n = sqrt((1 - alpha) / (1 + alpha)),
// and the first extreme reached from a launch speed v0 at u = 0 is
//   a_1 = v0 sqrt(m / (K (1 + alpha))).
// Per full cycle the energy ratio is ((1 - alpha)/(1 + alpha))^2 ~ exp(-4 alpha) for small alpha:
// a loss Delta W / W ~ 4 alpha, that of a viscous damping ratio D = alpha / pi
// (Delta W / W = 4 pi D).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dem/simulation.hpp"
#include "verification_support.hpp"

namespace {

TEST(LocalDamping, EnergyLostPerHalfCycle) {
  verification::ThreadCount threads(1);  // one ball: a parallel region per step only costs time
  constexpr double radius = 1.0e-3, density = 2670.0, stiffness = 2.0e5, v0 = 0.05;
  const double m = dem::sphere_mass(radius, density);
  const double kn = dem::series(stiffness, stiffness);
  const double K = 2.0 * kn;  // two contacts in parallel
  const double omega = std::sqrt(K / m);
  // Preload each contact with twice the undamped amplitude, so that neither ever opens.
  const double preload = 2.0 * v0 / omega;

  for (double alpha : {0.1, 0.3, 0.7}) {
    SCOPED_TRACE(alpha);
    dem::Particles p;
    const double z_mid = radius - preload;
    p.add(1, {0.0, 0.0, z_mid}, radius, density, 0, {0.0, 0.0, -v0});
    std::vector<dem::Wall> walls = {
        verification::plane_wall("bottom", {}, {0.0, 0.0, 1.0}, stiffness, 0.0),
        verification::plane_wall("top", {0.0, 0.0, 2.0 * z_mid}, {0.0, 0.0, -1.0}, stiffness, 0.0)};
    dem::MaterialTable mt({verification::ball_material(density, stiffness, 0.0)},
                          dem::Damping{0.0, 0.0, alpha});
    dem::SimulationSettings settings;
    // 2000 steps per undamped period: the sign of v is taken at the half step before the force,
    // so the switch between (1 + alpha) and (1 - alpha) lags by up to dt; at w dt = pi / 1000 the
    // resulting error of each energy ratio is far below the tolerance.
    settings.dt_s = 2.0 * std::numbers::pi / omega / 2000.0;
    dem::Simulation sim(std::move(p), std::move(mt), std::move(walls), settings);

    // Extremes of u = z - z_mid: where the half-step velocity changes sign.
    std::vector<double> extremes;
    double min_overlap = preload;
    double v_prev = sim.particles().velocity_m_s[0].z;
    for (int s = 0; s < 20000 && extremes.size() < 5; ++s) {
      const double u = sim.particles().position_m[0].z - z_mid;
      sim.step();
      const double v = sim.particles().velocity_m_s[0].z;
      // v changed sign over this step: the extreme is at the position the step started from,
      // to within the O((w dt)^2) error of sampling a maximum.
      if ((v_prev < 0.0) != (v < 0.0)) extremes.push_back(std::abs(u));
      v_prev = v;
      min_overlap = std::min(min_overlap, preload - std::abs(u));
    }
    ASSERT_EQ(extremes.size(), 5u);
    ASSERT_GT(min_overlap, 0.0) << "a contact opened: the spring is not linear any more";

    const double first = v0 * std::sqrt(m / (K * (1.0 + alpha)));
    const double energy_ratio = (1.0 - alpha) / (1.0 + alpha);
    // Tolerance 0.5 % on the first amplitude and on each half-cycle energy ratio.
    EXPECT_NEAR(extremes[0] / first, 1.0, 0.005)
        << "first amplitude " << extremes[0] << " m vs v0 sqrt(m/(K(1+alpha))) = " << first
        << " m (tolerance 0.5 %)";
    for (std::size_t k = 1; k < extremes.size(); ++k) {
      const double measured = (extremes[k] * extremes[k]) / (extremes[k - 1] * extremes[k - 1]);
      std::printf("alpha %.1f, half cycle %zu: energy ratio %.6f (formula (1-a)/(1+a) = %.6f)\n",
                  alpha, k, measured, energy_ratio);
      EXPECT_NEAR(measured / energy_ratio, 1.0, 0.005)
          << "half cycle " << k << ": energy ratio " << measured
          << " vs (1-alpha)/(1+alpha) = " << energy_ratio << " (tolerance 0.5 %)";
    }
  }
}

}  // namespace
