// Mean, sample standard deviation (n - 1) and range of a set of numbers: the one definition that
// the sweep's seed statistics (study/seed_statistics) and the report's seed bands
// (report/seed_band) share.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace report {

struct SampleStats {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  // 0 for n < 2
  double min = 0.0, max = 0.0;
};

inline SampleStats sample_stats(const std::vector<double>& v) {
  SampleStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double squares = 0.0;
  for (double x : v) squares += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(squares / static_cast<double>(v.size() - 1)) : 0.0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

}  // namespace report
