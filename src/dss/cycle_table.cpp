#include "dss/cycle_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dss {

namespace {
CycleRecord reduce(std::int64_t cycle, const std::vector<const Sample*>& loop,
                   std::int64_t per_cycle) {
  CycleRecord c;
  c.cycle = cycle;
  const Sample* lo = loop.front();
  const Sample* hi = loop.front();
  c.tau_max_Pa = c.tau_min_Pa = loop.front()->tau_xz_Pa;
  c.r_u_max = loop.front()->r_u;
  for (const Sample* s : loop) {
    if (s->gamma > hi->gamma) hi = s;
    if (s->gamma < lo->gamma) lo = s;
    c.tau_max_Pa = std::max(c.tau_max_Pa, s->tau_xz_Pa);
    c.tau_min_Pa = std::min(c.tau_min_Pa, s->tau_xz_Pa);
    c.r_u_max = std::max(c.r_u_max, s->r_u);
  }
  c.gamma_max = hi->gamma;
  c.gamma_min = lo->gamma;
  c.eps_v_end = loop.back()->eps_v;
  c.gamma_end = loop.back()->gamma;
  c.tau_end_Pa = loop.back()->tau_xz_Pa;
  const double span = c.gamma_max - c.gamma_min;
  if (span > 0.0) {
    c.secant_modulus_Pa = (hi->tau_xz_Pa - lo->tau_xz_Pa) / span;
    // Loop area: the trapezoid integral of tau d gamma around the samples, closed back to the
    // first.
    double area = 0.0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Sample* a = loop[k];
      const Sample* b = loop[(k + 1) % loop.size()];
      area += 0.5 * (a->tau_xz_Pa + b->tau_xz_Pa) * (b->gamma - a->gamma);
    }
    const double gamma_a = 0.5 * span;
    const double stored = 0.5 * std::abs(c.secant_modulus_Pa) * gamma_a * gamma_a;
    // Clockwise loops (tau leads on loading) have a negative signed area in the (gamma, tau) plane.
    c.damping_ratio = stored > 0.0 ? std::abs(area) / (4.0 * std::numbers::pi * stored) : 0.0;
  }
  c.complete = static_cast<std::int64_t>(loop.size()) >= per_cycle;
  return c;
}
}  // namespace

std::vector<CycleRecord> cycle_table(const std::vector<Sample>& samples, std::int64_t per_cycle) {
  std::vector<CycleRecord> out;
  std::vector<const Sample*> loop;
  std::int64_t current = 1;
  for (const Sample& s : samples) {
    if (s.stage != Stage::shear) continue;
    // The sample that ends a cycle belongs to it (and also starts the next one).
    const std::int64_t cycle = static_cast<std::int64_t>(std::floor(s.cycles + 1e-9)) + 1;
    if (cycle > current && !loop.empty()) {
      const Sample* closing = &s;
      loop.push_back(closing);
      out.push_back(reduce(current, loop, per_cycle + 1));
      loop.assign(1, closing);
      current = cycle;
      continue;
    }
    loop.push_back(&s);
  }
  if (loop.size() > 1) out.push_back(reduce(current, loop, per_cycle + 1));
  return out;
}

}  // namespace dss
