// Central-difference integration of every ball (the formulas are in leapfrog.hpp). The time step
// itself uses the fused pass in forces.cpp, which applies the same per-ball update.
#include <algorithm>
#include <cmath>

#include "dem/leapfrog.hpp"
#include "dem/simulation.hpp"

namespace dem {

double integrate(Particles& p, const Damping& damping, const Vec3& g, double dt,
                 const std::vector<Vec3>& x_build) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const LeapfrogSettings s{dt, g, damping.local_alpha};
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    max_d2 = std::max(max_d2, leapfrog_ball(p, static_cast<std::size_t>(i), s, x_build[i]));
  }
  return std::sqrt(max_d2);
}

}  // namespace dem
