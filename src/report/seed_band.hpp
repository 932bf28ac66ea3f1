// The spread of one quantity over the seeds of a case: the curves (y against shear strain) are
// interpolated linearly onto a common strain grid, and at each grid point the mean, the sample
// standard deviation, the minimum and the maximum are taken over the curves. Seeds sample their
// histories at different strains, so only values on a shared grid can be combined honestly.
#pragma once

#include <cstddef>
#include <vector>

namespace report {

// One curve, e.g. stress ratio against gamma (%); x is expected not to decrease, as in a
// monotonic shear stage. Points where x or y is not finite are left out.
struct Curve {
  std::vector<double> x, y;
};

struct Band {
  std::size_t curves = 0;  // how many curves went into it (those with a finite point)
  std::vector<double> x, mean, sd, min, max;
};

// The band of `curves` on `points` evenly spaced x values over the range every curve covers
// (from the largest first x to the smallest last x), so that nothing is extrapolated. sd is the
// sample standard deviation (n - 1), 0 for one curve. Empty when no curve has a finite point or
// the ranges do not overlap; one point when they meet at a single x.
Band seed_band(const std::vector<Curve>& curves, std::size_t points = 200);

}  // namespace report
