// Head-on impacts with a viscous normal dashpot against the analytic linear spring-dashpot
// solution. For m* x'' + c x' + k x = 0 with c = 2 beta sqrt(m* k), x(0) = 0, x'(0) = v0 (the
// dashpot is not clipped, docs/PHYSICS.md), the overlap is x = v0/w_d exp(-beta w_n t) sin(w_d t),
// w_n = sqrt(k/m*), w_d = w_n sqrt(1 - beta^2); it returns to zero at t_c = pi/w_d with speed
// v0 exp(-beta w_n t_c), so
//   restitution e = exp(-pi beta / sqrt(1 - beta^2)),  duration t_c = pi / (w_n sqrt(1 - beta^2)).
// The contact stiffness follows the ball-property convention: k = K/2 for two balls of stiffness K,
// k = series(K, K_wall) against a wall, where m* = m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

#include "dem/particles.hpp"
#include "dem/simulation.hpp"
#include "verification_support.hpp"

namespace {

using dem::Vec3;
using std::numbers::pi;

constexpr double kRadius = 1.0e-3;        // m
constexpr double kDensity = 2670.0;       // kg/m^3
constexpr double kBallStiffness = 1.0e5;  // N/m, ball property
constexpr double kWallStiffness = 3.0e5;  // N/m, wall property (differs, to test the series rule)
constexpr double kSpeed = 0.1;            // m/s, each body's approach speed
constexpr double kDampingRatios[] = {0.05, 0.3, 0.7};
// Time steps per contact duration. The dashpot acts on the half-step velocity v(t - dt/2) of the
// central-difference scheme, a lag that makes the restitution first-order accurate in dt: at
// beta = 0.7 it is about 5 % low at t_c/200, 2.4 % at t_c/400, 1.2 % at t_c/800. t_c/2000 puts
// the discretisation error well inside the 1 % tolerance for every beta.
constexpr double kStepsPerContact = 2000.0;

double expected_restitution(double beta) {
  return std::exp(-pi * beta / std::sqrt(1.0 - beta * beta));
}
double expected_duration(double k, double m_star, double beta) {
  return pi / (std::sqrt(k / m_star) * std::sqrt(1.0 - beta * beta));
}

struct Impact {
  double restitution;
  double duration_s;
};

// Steps `sim` through one impact. `overlap` gives the overlap at the current positions and
// `separation_speed` the normal relative velocity (positive apart). The entry and exit times are
// the zero crossings of the overlap, interpolated linearly between steps; the rebound speed is read
// a few steps after the exit, when no force acts any more.
Impact run_impact(dem::Simulation& sim, const std::function<double()>& overlap,
                  const std::function<double()>& separation_speed, double approach_speed) {
  const double dt = sim.settings().dt_s;
  double previous = overlap();
  EXPECT_LE(previous, 0.0) << "the bodies must start apart";
  double t_in = -1.0, t_out = -1.0;
  for (int s = 0; s < 1000000 && t_out < 0.0; ++s) {
    const double t0 = sim.time_s();
    sim.step();
    const double now = overlap();
    if (t_in < 0.0 && previous <= 0.0 && now > 0.0) t_in = t0 + dt * (-previous) / (now - previous);
    if (t_in >= 0.0 && previous > 0.0 && now <= 0.0) t_out = t0 + dt * previous / (previous - now);
    previous = now;
  }
  EXPECT_GE(t_in, 0.0) << "no contact began";
  EXPECT_GE(t_out, 0.0) << "the contact never ended";
  sim.run(5);
  return {separation_speed() / approach_speed, t_out - t_in};
}

dem::Simulation make_sim(dem::Particles p, double beta, std::vector<dem::Wall> walls, double dt) {
  dem::MaterialTable mt({verification::ball_material(kDensity, kBallStiffness, 0.5)},
                        dem::Damping{beta, beta, 0.0});
  dem::SimulationSettings s;
  s.dt_s = dt;
  return dem::Simulation(std::move(p), std::move(mt), std::move(walls), s);
}

void check(const Impact& got, double k, double m_star, double beta) {
  const double e = expected_restitution(beta);
  const double tc = expected_duration(k, m_star, beta);
  std::printf("beta %.2f: restitution %.6g (formula %.6g), duration %.6g s (formula %.6g s)\n",
              beta, got.restitution, e, got.duration_s, tc);
  // Tolerances from the task statement: restitution within 1 %, duration within 2 %.
  EXPECT_NEAR(got.restitution / e, 1.0, 0.01)
      << "restitution " << got.restitution << " vs exp(-pi b/sqrt(1-b^2)) = " << e
      << " (tolerance 1 %), beta = " << beta;
  EXPECT_NEAR(got.duration_s / tc, 1.0, 0.02)
      << "duration " << got.duration_s << " s vs pi/(w_n sqrt(1-b^2)) = " << tc
      << " s (tolerance 2 %), beta = " << beta;
}

TEST(ImpactRestitution, BallBall) {
  verification::ThreadCount threads(1);  // two balls: a parallel region per step only costs time
  for (double beta : kDampingRatios) {
    SCOPED_TRACE(beta);
    dem::Particles p;
    const double gap = 0.01 * kRadius;
    p.add(1, {-(kRadius + gap), 0.0, 0.0}, kRadius, kDensity, 0, {kSpeed, 0.0, 0.0});
    p.add(2, {kRadius + gap, 0.0, 0.0}, kRadius, kDensity, 0, {-kSpeed, 0.0, 0.0});
    const double m = dem::sphere_mass(kRadius, kDensity);
    const double k = dem::series(kBallStiffness, kBallStiffness);  // K/2
    const double m_star = 0.5 * m;
    dem::Simulation sim =
        make_sim(p, beta, {}, expected_duration(k, m_star, beta) / kStepsPerContact);
    auto by_tag = [&sim](std::uint32_t tag) {
      const dem::Particles& q = sim.particles();
      for (std::size_t i = 0; i < q.size(); ++i)
        if (q.tag[i] == tag) return i;
      return std::size_t{0};
    };
    auto overlap = [&] {
      const dem::Particles& q = sim.particles();
      return 2.0 * kRadius - dem::norm(q.position_m[by_tag(1)] - q.position_m[by_tag(0)]);
    };
    auto separation = [&] {
      const dem::Particles& q = sim.particles();
      return q.velocity_m_s[by_tag(1)].x - q.velocity_m_s[by_tag(0)].x;
    };
    check(run_impact(sim, overlap, separation, 2.0 * kSpeed), k, m_star, beta);
  }
}

TEST(ImpactRestitution, BallPlane) {
  verification::ThreadCount threads(1);
  for (double beta : kDampingRatios) {
    SCOPED_TRACE(beta);
    dem::Particles p;
    p.add(1, {0.0, 0.0, 1.01 * kRadius}, kRadius, kDensity, 0, {0.0, 0.0, -kSpeed});
    const double m = dem::sphere_mass(kRadius, kDensity);
    const double k = dem::series(kBallStiffness, kWallStiffness);
    std::vector<dem::Wall> walls = {
        verification::plane_wall("floor", {}, {0.0, 0.0, 1.0}, kWallStiffness, 0.5)};
    dem::Simulation sim =
        make_sim(p, beta, walls, expected_duration(k, m, beta) / kStepsPerContact);
    auto overlap = [&] { return kRadius - sim.particles().position_m[0].z; };
    auto separation = [&] { return sim.particles().velocity_m_s[0].z; };
    check(run_impact(sim, overlap, separation, kSpeed), k, m, beta);
  }
}

TEST(ImpactRestitution, BallCylinderRadialOutward) {
  verification::ThreadCount threads(1);
  const double cylinder_radius = 10.0 * kRadius;
  for (double beta : kDampingRatios) {
    SCOPED_TRACE(beta);
    dem::Particles p;
    p.add(1, {cylinder_radius - 1.01 * kRadius, 0.0, 0.0}, kRadius, kDensity, 0,
          {kSpeed, 0.0, 0.0});
    const double m = dem::sphere_mass(kRadius, kDensity);
    const double k = dem::series(kBallStiffness, kWallStiffness);
    std::vector<dem::Wall> walls = {
        verification::z_cylinder_wall("lateral", {}, cylinder_radius, kWallStiffness, 0.5)};
    dem::Simulation sim =
        make_sim(p, beta, walls, expected_duration(k, m, beta) / kStepsPerContact);
    auto overlap = [&] {
      const Vec3& x = sim.particles().position_m[0];
      return std::hypot(x.x, x.y) + kRadius - cylinder_radius;
    };
    auto separation = [&] { return -sim.particles().velocity_m_s[0].x; };
    check(run_impact(sim, overlap, separation, kSpeed), k, m, beta);
  }
}

}  // namespace
