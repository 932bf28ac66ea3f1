// One ball's central-difference (leapfrog) update, as PFC: v(t + dt/2) = v(t - dt/2) + dt F(t)/m
// and x(t + dt) = x(t) + dt v(t + dt/2); spins likewise with I = 2/5 m r^2. PFC's local damping
// acts on each degree of freedom of the resultant: F <- F - alpha |F| sign(v), v the last
// half-step value. Shared by integrate() and the fused force-and-move pass, so both give the same
// bits.
#pragma once

#include <cmath>

#include "dem/particles.hpp"

namespace dem {

struct LeapfrogSettings {
  double dt_s = 0.0;
  Vec3 gravity_m_s2;
  double local_alpha = 0.0;  // PFC local damping; 0 is off
};

inline double local_damped(double f, double v, double alpha) {
  const double s = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return f - alpha * std::abs(f) * s;
}
inline Vec3 local_damped(const Vec3& f, const Vec3& v, double alpha) {
  return {local_damped(f.x, v.x, alpha), local_damped(f.y, v.y, alpha),
          local_damped(f.z, v.z, alpha)};
}

// Moves ball i with the resultant contact force f and torque t already in p.force_N[i],
// p.torque_N_m[i]; returns the squared distance from x_build, m^2.
inline double leapfrog_ball(Particles& p, std::size_t i, const LeapfrogSettings& s,
                            const Vec3& x_build) {
  Vec3 f = p.force_N[i] + s.gravity_m_s2 * p.mass_kg[i];
  Vec3 t = p.torque_N_m[i];
  if (s.local_alpha > 0.0) {
    f = local_damped(f, p.velocity_m_s[i], s.local_alpha);
    t = local_damped(t, p.spin_rad_s[i], s.local_alpha);
  }
  p.velocity_m_s[i] += f * (s.dt_s * p.inv_mass_per_kg[i]);
  p.spin_rad_s[i] += t * (s.dt_s * p.inv_inertia_per_kg_m2[i]);
  p.position_m[i] += p.velocity_m_s[i] * s.dt_s;
  return norm2(p.position_m[i] - x_build);
}

}  // namespace dem
