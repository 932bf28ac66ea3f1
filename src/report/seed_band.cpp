#include "report/seed_band.hpp"

#include <algorithm>
#include <cmath>

#include "report/sample_stats.hpp"

namespace report {

namespace {

Curve finite_points(const Curve& c) {
  Curve out;
  for (std::size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) {
    if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) continue;
    out.x.push_back(c.x[i]);
    out.y.push_back(c.y[i]);
  }
  return out;
}

// y at x, linear between the two points around it. `i` is the segment the previous (smaller) x
// fell in, so that one pass over the grid walks each curve once.
double interpolate(const Curve& c, double x, std::size_t& i) {
  if (c.x.size() == 1) return c.y.front();
  while (i + 2 < c.x.size() && c.x[i + 1] < x) ++i;
  const double x0 = c.x[i], x1 = c.x[i + 1];
  if (!(x1 > x0)) return c.y[i + 1];  // a repeated strain: its later value
  const double t = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  return c.y[i] + t * (c.y[i + 1] - c.y[i]);
}

}  // namespace

Band seed_band(const std::vector<Curve>& curves, std::size_t points) {
  std::vector<Curve> used;
  for (const Curve& c : curves) {
    Curve f = finite_points(c);
    if (!f.x.empty()) used.push_back(std::move(f));
  }
  Band band;
  band.curves = used.size();
  if (used.empty() || points == 0) return band;
  double lo = used.front().x.front(), hi = used.front().x.back();
  for (const Curve& c : used) {
    lo = std::max(lo, c.x.front());
    hi = std::min(hi, c.x.back());
  }
  if (lo > hi) return band;

  const std::size_t n = (lo == hi || points == 1) ? 1 : points;
  std::vector<std::size_t> segment(used.size(), 0);
  std::vector<double> values(used.size());
  for (std::size_t j = 0; j < n; ++j) {
    // The last point exactly at hi, whatever the rounding of the steps before it.
    const double x = j + 1 == n ? hi : lo + (hi - lo) * static_cast<double>(j) / (n - 1);
    for (std::size_t k = 0; k < used.size(); ++k) values[k] = interpolate(used[k], x, segment[k]);
    const SampleStats s = sample_stats(values);
    band.x.push_back(x);
    band.mean.push_back(s.mean);
    band.sd.push_back(s.sd);
    band.min.push_back(s.min);
    band.max.push_back(s.max);
  }
  return band;
}

}  // namespace report
