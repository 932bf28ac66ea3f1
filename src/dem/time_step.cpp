#include "dem/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dem {

double damped_oscillator_limit(double omega, double zeta) {
  return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

namespace {
// One contact between a ball (mass m, radius r) and a partner of inverse mass inv_m2 and inverse
// rotational compliance r2^2 / I2 (zero for a wall), with the given pair constants.
void contact_modes(double m, double inv_m2, double rot2, const PairConstants& pc, const Damping& d,
                   const char* who_n, const char* who_t, double factor, CriticalTimeStep& best) {
  // Normal: reduced mass m*; zeta = beta_n by construction of c_n = 2 beta sqrt(m* k).
  const double inv_reduced = 1.0 / m + inv_m2;
  const double m_star = 1.0 / inv_reduced;
  const double dt_n =
      damped_oscillator_limit(factor * std::sqrt(pc.kn / m_star), factor * d.normal_ratio);
  // Tangential: the contact point of a sphere also moves by rotation, r^2/I = 2.5/m, so the mode
  // mass is 1/(1/m1 + 1/m2 + r1^2/I1 + r2^2/I2); c_s uses m*, so zeta_t = beta_s sqrt(m*/m_t).
  const double m_t = 1.0 / (inv_reduced + 2.5 / m + rot2);
  const double zeta_t = factor * d.shear_ratio * std::sqrt(m_star / m_t);
  const double dt_t = pc.ks > 0.0 ? damped_oscillator_limit(factor * std::sqrt(pc.ks / m_t), zeta_t)
                                  : std::numeric_limits<double>::infinity();
  if (dt_n < best.dt_s) best = {dt_n, who_n};
  if (dt_t < best.dt_s) best = {dt_t, who_t};
}
}  // namespace

namespace {
CriticalTimeStep modes_bound(const Particles& p, const MaterialTable& mt,
                             const std::vector<Wall>& walls, double factor) {
  CriticalTimeStep best{std::numeric_limits<double>::infinity(), "none"};
  if (p.size() == 0) return best;
  // The lightest ball of each material sets that material's fastest modes.
  std::vector<double> lightest(mt.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    lightest[p.material[i]] = std::min(lightest[p.material[i]], p.mass_kg[i]);
  }
  const Damping& d = mt.damping();
  static const char* single[] = {"ball-ball normal", "ball-ball tangential", "ball-wall normal",
                                 "ball-wall tangential"};
  static const char* assembly[] = {"assembly ball-ball normal", "assembly ball-ball tangential",
                                   "assembly ball-wall normal", "assembly ball-wall tangential"};
  const char* const* names = factor > 1.0 ? assembly : single;
  for (std::uint16_t a = 0; a < mt.size(); ++a) {
    if (!std::isfinite(lightest[a])) continue;
    const double m = lightest[a];
    for (std::uint16_t b = 0; b < mt.size(); ++b) {
      if (!std::isfinite(lightest[b])) continue;
      contact_modes(m, 1.0 / lightest[b], 2.5 / lightest[b], mt.pair(a, b), d, names[0], names[1],
                    factor, best);
    }
    for (const Wall& w : walls) {
      contact_modes(
          m, 0.0, 0.0,
          mt.wall_pair(a, w.normal_stiffness_N_per_m, w.shear_stiffness_N_per_m, w.friction), d,
          names[2], names[3], factor, best);
    }
  }
  return best;
}
}  // namespace

CriticalTimeStep critical_time_step(const Particles& p, const MaterialTable& mt,
                                    const std::vector<Wall>& walls) {
  return modes_bound(p, mt, walls, 1.0);
}

CriticalTimeStep assembly_time_step(const Particles& p, const MaterialTable& mt,
                                    const std::vector<Wall>& walls, double coordination) {
  return modes_bound(p, mt, walls, std::sqrt(std::max(coordination, 1.0)));
}

double pfc_time_step_estimate(const Particles& p, const MaterialTable& mt, int contacts) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = mt.material(p.material[i]);
    const double k =
        std::max(contacts, 1) * std::max(m.normal_stiffness_N_per_m, m.shear_stiffness_N_per_m);
    dt = std::min(dt, std::sqrt(p.mass_kg[i] / k));
  }
  return dt;
}

}  // namespace dem
