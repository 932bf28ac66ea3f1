#include "dss/summary.hpp"

namespace dss {

std::optional<double> at_gamma(const std::vector<Sample>& samples, double gamma,
                               double Sample::*field) {
  const Sample* before = nullptr;
  for (const Sample& s : samples) {
    if (s.stage != Stage::shear) continue;
    if (s.gamma >= gamma) {
      if (!before || s.gamma == before->gamma) return s.*field;
      const double t = (gamma - before->gamma) / (s.gamma - before->gamma);
      return before->*field + t * (s.*field - before->*field);
    }
    before = &s;
  }
  return std::nullopt;
}

CurvePoint curve_point(const std::vector<Sample>& samples) {
  CurvePoint c;
  bool any = false;
  for (const Sample& s : samples) {
    if (s.stage != Stage::shear) continue;
    if (!any || s.stress_ratio > c.peak_stress_ratio) {
      c.peak_stress_ratio = s.stress_ratio;
      c.gamma_at_peak = s.gamma;
      any = true;
    }
  }
  c.stress_ratio_at_5pct = at_gamma(samples, 0.05, &Sample::stress_ratio);
  c.eps_v_at_5pct = at_gamma(samples, 0.05, &Sample::eps_v);
  c.k_at_5pct = at_gamma(samples, 0.05, &Sample::k_ms);
  return c;
}

}  // namespace dss
