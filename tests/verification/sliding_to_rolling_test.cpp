// A sphere launched without spin along a frictional plane (the classic bowling-ball problem).
// While it slides the Coulomb force mu m g opposes the slip, so
//   v(t) = v0 - mu g t,   w(t) = (mu m g r / I) t = (5/2) mu g t / r   (I = 2/5 m r^2),
// and slip v - w r vanishes at t_s = 2 v0 / (7 mu g), after which it rolls without slipping at
//   v = 5/7 v0   (angular momentum about the contact point is conserved).
// The ball starts at its static overlap m g / k_n, so no normal oscillation is excited.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/simulation.hpp"
#include "dem/time_step.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;

TEST(SlidingToRolling, DecelerationThenFiveSevenths) {
  verification::ThreadCount threads(1);  // one ball: a parallel region per step only costs time
  constexpr double radius = 1.0e-3, density = 2670.0, stiffness = 5.0e5, mu = 0.3, g = 9.81;
  constexpr double v0 = 0.1;  // m/s
  const double m = dem::sphere_mass(radius, density);
  const double kn = dem::series(stiffness, stiffness);  // ball against a wall of the same K
  const double static_overlap = m * g / kn;

  dem::Particles p;
  p.add(1, {0.0, 0.0, radius - static_overlap}, radius, density, 0, {v0, 0.0, 0.0});
  std::vector<dem::Wall> walls = {
      verification::plane_wall("floor", {}, {0.0, 0.0, 1.0}, stiffness, mu)};
  // No damping: the shear dashpot would be inactive while sliding anyway (PFC), and the normal
  // mode is not excited. The ball's own friction is irrelevant: a ball-wall contact takes the
  // wall's.
  dem::MaterialTable mt({verification::ball_material(density, stiffness, 0.0)}, dem::Damping{});
  const double dt_crit = dem::critical_time_step(p, mt, walls).dt_s;
  dem::SimulationSettings settings;
  settings.dt_s = 0.1 * dt_crit;
  settings.gravity_m_s2 = {0.0, 0.0, -g};
  dem::Simulation sim(std::move(p), std::move(mt), std::move(walls), settings);
  const double dt = sim.settings().dt_s;

  const double t_slide = 2.0 * v0 / (7.0 * mu * g);
  // Record v_x and the slip at the contact point, v_x - w_y (r - delta/2), at each half step.
  std::vector<double> t, v, slip;
  const auto steps = static_cast<std::int64_t>(3.0 * t_slide / dt);
  for (std::int64_t s = 0; s < steps; ++s) {
    sim.step();
    const dem::Particles& q = sim.particles();
    const double overlap = radius - q.position_m[0].z;
    t.push_back(sim.time_s() - 0.5 * dt);  // the velocity is at the half step
    v.push_back(q.velocity_m_s[0].x);
    slip.push_back(q.velocity_m_s[0].x - q.spin_rad_s[0].y * (radius - 0.5 * overlap));
  }

  // Deceleration: least-squares slope of v(t) over the middle of the sliding phase.
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 0.1 * t_slide || t[k] > 0.9 * t_slide) continue;
    st += t[k], sv += v[k], stt += t[k] * t[k], stv += t[k] * v[k], ++n;
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  // The slip-to-stick time: the first half step where the slip has fallen to 1e-3 v0.
  double t_stick = -1.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (slip[k] < 1e-3 * v0) {
      t_stick = t[k];
      break;
    }
  }
  // At the stick transition the incremental shear spring is left loaded with mu m g and then
  // oscillates in the tangential mode (w_t = sqrt(7/2) w_n for a ball on a wall) with no damping to
  // stop it, so the instantaneous velocity carries a ripple. Averaging over a window of many
  // tangential periods (here from 1.5 t_s to 3 t_s, some 600 periods) removes it.
  double rolling = 0.0;
  int rolling_n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 1.5 * t_slide) rolling += v[k], ++rolling_n;
  }
  rolling /= rolling_n;
  double ripple = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 1.5 * t_slide) ripple = std::max(ripple, std::abs(v[k] - rolling));
  }

  std::printf(
      "sliding: deceleration %.6g m/s^2 (mu g = %.6g), stick at %.6g s (2 v0/(7 mu g) = "
      "%.6g s), rolling %.6g m/s (5/7 v0 = %.6g m/s), ripple +-%.3g m/s\n",
      -slope, mu * g, t_stick, t_slide, rolling, 5.0 / 7.0 * v0, ripple);
  // Tolerance from the task statement: 1 % on each.
  EXPECT_NEAR(-slope / (mu * g), 1.0, 0.01)
      << "deceleration " << -slope << " m/s^2 vs mu g = " << mu * g << " (tolerance 1 %)";
  EXPECT_NEAR(t_stick / t_slide, 1.0, 0.01)
      << "stick time " << t_stick << " s vs 2 v0/(7 mu g) = " << t_slide << " s (tolerance 1 %)";
  EXPECT_NEAR(rolling / (5.0 / 7.0 * v0), 1.0, 0.01)
      << "rolling speed " << rolling << " m/s vs 5/7 v0 = " << 5.0 / 7.0 * v0 << " (tolerance 1 %)";
  // Rolling without slip: the mean slip over the window is a tiny fraction of the speed.
  double mean_slip = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 1.5 * t_slide) mean_slip += slip[k];
  }
  mean_slip /= rolling_n;
  EXPECT_LT(std::abs(mean_slip), 1e-3 * v0)
      << "mean slip " << mean_slip << " m/s while rolling (tolerance 1e-3 v0)";
}

}  // namespace
