#include "dss/summary.hpp"

#include <numbers>

namespace dss {

namespace {

// The two shear-stage samples around strain gamma and where gamma lies between them (t = 0 at
// the first); `before` is null when the first sample reaches gamma. Empty when none does.
struct Bracket {
  const Sample* before;
  const Sample* after;
  double t;
};

std::optional<Bracket> bracket(const std::vector<Sample>& samples, double gamma) {
  const Sample* before = nullptr;
  for (const Sample& s : samples) {
    if (s.stage != Stage::shear) continue;
    if (s.gamma >= gamma) {
      if (!before || s.gamma == before->gamma) return Bracket{nullptr, &s, 0.0};
      return Bracket{before, &s, (gamma - before->gamma) / (s.gamma - before->gamma)};
    }
    before = &s;
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> at_gamma(const std::vector<Sample>& samples, double gamma,
                               double Sample::*field) {
  const std::optional<Bracket> b = bracket(samples, gamma);
  if (!b) return std::nullopt;
  if (!b->before) return b->after->*field;
  return b->before->*field + b->t * (b->after->*field - b->before->*field);
}

std::optional<double> axis_at_gamma(const std::vector<Sample>& samples, double gamma,
                                    double Sample::*field) {
  const std::optional<Bracket> b = bracket(samples, gamma);
  if (!b) return std::nullopt;
  if (!b->before) return b->after->*field;
  const double pi = std::numbers::pi, a0 = b->before->*field;
  double a1 = b->after->*field;
  if (a1 - a0 > 0.5 * pi) a1 -= pi;  // the other end of the same axis is nearer
  if (a0 - a1 > 0.5 * pi) a1 += pi;
  const double a = a0 + b->t * (a1 - a0);
  return a > 0.5 * pi ? a - pi : (a <= -0.5 * pi ? a + pi : a);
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
  c.sigma1_angle_at_5pct = axis_at_gamma(samples, 0.05, &Sample::sigma1_angle_rad);
  c.fabric_angle_at_5pct = axis_at_gamma(samples, 0.05, &Sample::fabric_angle_rad);
  return c;
}

}  // namespace dss
