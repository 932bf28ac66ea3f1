// One ball's central-difference (leapfrog) update, as PFC: v(t + dt/2) = v(t - dt/2) + dt F(t)/m
// and x(t + dt) = x(t) + dt v(t + dt/2); spins likewise with I = 2/5 m r^2. PFC's local damping
// acts on each degree of freedom of the resultant: F <- F - alpha |F| sign(v), v the last
// half-step value. Written once as a template over the number type (double for one ball, Lanes
// for one ball per SIMD lane, as the contact law), and shared by integrate() and the fused
// force-and-move pass, so that every way of moving a ball gives the same bits.
#pragma once

#include <cmath>

#include "dem/lanes.hpp"
#include "dem/particles.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp

namespace dem {

struct LeapfrogSettings {
  double dt_s = 0.0;
  Vec3 gravity_m_s2;
  double local_alpha = 0.0;  // PFC local damping; 0 is off
};

template <class R>
inline R local_damped(R f, R v, double alpha) {
  const R zero{}, one = zero + 1.0;
  const R s = select(v > 0.0, one, select(v < 0.0, zero - 1.0, zero));
  return f - alpha * magnitude(f) * s;
}
template <class R>
inline Vector3<R> local_damped(const Vector3<R>& f, const Vector3<R>& v, double alpha) {
  return {local_damped(f.x, v.x, alpha), local_damped(f.y, v.y, alpha),
          local_damped(f.z, v.z, alpha)};
}

// Moves one ball (x position, v velocity, w spin, updated in place) under the resultant contact
// force f and torque t; returns the squared distance from x_build, m^2.
template <class R>
[[gnu::always_inline]] inline R leapfrog_step(Vector3<R>& x, Vector3<R>& v, Vector3<R>& w,
                                              Vector3<R> f, Vector3<R> t, R mass, R inv_mass,
                                              R inv_inertia, const Vector3<R>& x_build,
                                              const LeapfrogSettings& s) {
  f = {f.x + s.gravity_m_s2.x * mass, f.y + s.gravity_m_s2.y * mass, f.z + s.gravity_m_s2.z * mass};
  if (s.local_alpha > 0.0) {
    f = local_damped(f, v, s.local_alpha);
    t = local_damped(t, w, s.local_alpha);
  }
  v = v + f * (s.dt_s * inv_mass);
  w = w + t * (s.dt_s * inv_inertia);
  x = x + v * s.dt_s;
  const Vector3<R> d = x - x_build;
  return dot(d, d);
}

// Moves ball i with the resultant contact force f and torque t already in p.force_N[i],
// p.torque_N_m[i]; returns the squared distance from x_build, m^2.
inline double leapfrog_ball(Particles& p, std::size_t i, const LeapfrogSettings& s,
                            const Vec3& x_build) {
  const auto in = [](const Vec3& a) { return Vector3<double>{a.x, a.y, a.z}; };
  Vector3<double> x = in(p.position_m[i]), v = in(p.velocity_m_s[i]), w = in(p.spin_rad_s[i]);
  const double d2 = leapfrog_step(x, v, w, in(p.force_N[i]), in(p.torque_N_m[i]), p.mass_kg[i],
                                  p.inv_mass_per_kg[i], p.inv_inertia_per_kg_m2[i], in(x_build), s);
  p.position_m[i] = {x.x, x.y, x.z};
  p.velocity_m_s[i] = {v.x, v.y, v.z};
  p.spin_rad_s[i] = {w.x, w.y, w.z};
  return d2;
}

}  // namespace dem

#pragma GCC diagnostic pop
