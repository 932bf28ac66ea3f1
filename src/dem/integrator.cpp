// Central-difference (leapfrog) integration, as PFC: v(t + dt/2) = v(t - dt/2) + dt F(t)/m and
// x(t + dt) = x(t) + dt v(t + dt/2); spins likewise with I = 2/5 m r^2. PFC's local damping acts on
// each degree of freedom of the resultant: F <- F - alpha |F| sign(v), v the last half-step value.
#include <cmath>

#include "dem/simulation.hpp"

namespace dem {

namespace {
inline double local_damped(double f, double v, double alpha) {
  const double s = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return f - alpha * std::abs(f) * s;
}
inline Vec3 local_damped(const Vec3& f, const Vec3& v, double alpha) {
  return {local_damped(f.x, v.x, alpha), local_damped(f.y, v.y, alpha),
          local_damped(f.z, v.z, alpha)};
}
}  // namespace

double integrate(Particles& p, const Damping& damping, const Vec3& g, double dt,
                 const std::vector<Vec3>& x_build) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const double alpha = damping.local_alpha;
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3 f = p.force_N[i] + g * p.mass_kg[i];
    Vec3 t = p.torque_N_m[i];
    if (alpha > 0.0) {
      f = local_damped(f, p.velocity_m_s[i], alpha);
      t = local_damped(t, p.spin_rad_s[i], alpha);
    }
    p.velocity_m_s[i] += f * (dt * p.inv_mass_per_kg[i]);
    p.spin_rad_s[i] += t * (dt * p.inv_inertia_per_kg_m2[i]);
    p.position_m[i] += p.velocity_m_s[i] * dt;
    max_d2 = std::max(max_d2, norm2(p.position_m[i] - x_build[i]));
  }
  return std::sqrt(max_d2);
}

}  // namespace dem
