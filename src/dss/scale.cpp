#include "dss/scale.hpp"

#include <algorithm>

namespace dss {

ScaleNotes scale_case(CaseSpec& spec, double scale) {
  apply_scale(spec, scale);
  return {fit_measurement_sphere(spec)};
}

std::optional<double> fit_measurement_sphere(CaseSpec& spec) {
  const double limit = 0.5 * std::min(spec.specimen.height_m, spec.specimen.diameter_m) -
                       0.5 * spec.specimen.ball_diameter_m;
  const double radius = spec.measurement.sphere_radius_m;
  if (!(radius > limit && limit > 0.0)) return std::nullopt;
  spec.measurement.sphere_radius_m = limit;
  return radius;
}

}  // namespace dss
