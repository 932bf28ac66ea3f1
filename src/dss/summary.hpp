// Summary: the numbers a DSS run is judged by (summary.json's first keys, docs/PHYSICS.md),
// derived from the run's samples and its end of consolidation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dss/dss_run.hpp"

namespace dss {

struct CurvePoint {
  double peak_stress_ratio = 0.0;
  double gamma_at_peak = 0.0;
  std::optional<double> stress_ratio_at_5pct, eps_v_at_5pct, k_at_5pct;
  // The sphere's major principal stress and strong-fabric directions, radians (Sample).
  std::optional<double> sigma1_angle_at_5pct, fabric_angle_at_5pct;
};

// Peak of the sampled stress ratio in the shear stage and values at gamma = 5 % (linear
// interpolation between the two samples around it; empty when the run stopped short of 5 %).
CurvePoint curve_point(const std::vector<Sample>& samples);

// Linear interpolation of a shear-stage quantity at strain gamma (fraction).
std::optional<double> at_gamma(const std::vector<Sample>& samples, double gamma,
                               double Sample::*field);
// The same for the direction of an axis, radians in (-pi/2, pi/2] (Sample::sigma1_angle_rad):
// interpolated the short way round, since an axis at a and at a + pi is one (89 and -89 degrees
// are 2 degrees apart, and halfway between them is 90).
std::optional<double> axis_at_gamma(const std::vector<Sample>& samples, double gamma,
                                    double Sample::*field);

}  // namespace dss
