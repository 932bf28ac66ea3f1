#include "dss/cyclic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dss {

double waveform(Waveform w, double cycles) {
  if (w == Waveform::sine) return std::sin(2.0 * std::numbers::pi * cycles);
  // Triangle of unit period: up from 0 to 1 over the first quarter, down to -1 by three
  // quarters, back to 0 at the end.
  const double u = cycles - std::floor(cycles);
  if (u < 0.25) return 4.0 * u;
  if (u < 0.75) return 2.0 - 4.0 * u;
  return 4.0 * u - 4.0;
}

double strain_target(const CyclicSpec& c, double t_s) {
  return c.gamma_amplitude * waveform(c.waveform, c.frequency_Hz * t_s);
}

double stress_target(const CyclicSpec& c, double sigma_zz_0_Pa, double t_s) {
  return c.csr * sigma_zz_0_Pa * waveform(c.waveform, c.frequency_Hz * t_s);
}

double stress_control_rate(double tau, double target, double area, double height, double dt,
                           double ks_sum, int contacts, double dashpot, double alpha,
                           double max_rate) {
  const double response = 0.5 * height * (ks_sum * dt + dashpot * contacts);  // N s per unit rate
  if (contacts == 0 || response <= 0.0) return 0.0;
  return std::clamp(alpha * area * (target - tau) / response, -max_rate, max_rate);
}

void note_cyclic_sample(const CyclicSpec& c, double gamma, double r_u, double cycles,
                        ShearState& s) {
  s.gamma_sa_max = std::max(s.gamma_sa_max, std::abs(gamma));
  s.r_u_max = std::max(s.r_u_max, r_u);
  if (!s.gamma_criterion_met && std::abs(gamma) >= c.liquefaction_gamma_sa) {
    s.gamma_criterion_met = true;
    s.cycles_at_gamma_criterion = cycles;
  }
  if (!s.r_u_criterion_met && r_u >= c.liquefaction_r_u) {
    s.r_u_criterion_met = true;
    s.cycles_at_r_u_criterion = cycles;
  }
  if (s.liquefied) return;
  bool met = false;
  switch (c.criterion) {
    case LiquefactionCriterion::either:
      met = s.gamma_criterion_met || s.r_u_criterion_met;
      break;
    case LiquefactionCriterion::both:
      met = s.gamma_criterion_met && s.r_u_criterion_met;
      break;
    case LiquefactionCriterion::gamma:
      met = s.gamma_criterion_met;
      break;
    case LiquefactionCriterion::r_u:
      met = s.r_u_criterion_met;
      break;
  }
  if (met) {
    s.liquefied = true;
    s.cycles_at_liquefaction = cycles;
  }
}

}  // namespace dss
