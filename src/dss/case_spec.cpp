#include "dss/case_spec.hpp"

#include <algorithm>
#include <cmath>

namespace dss {

const char* shear_mode_name(ShearMode m) {
  switch (m) {
    case ShearMode::drained:
      return "drained";
    case ShearMode::constant_volume:
      return "constant_volume";
    case ShearMode::cyclic:
      return "cyclic";
  }
  return "?";
}

std::optional<ShearMode> shear_mode_from_name(const std::string& name) {
  for (ShearMode m : {ShearMode::drained, ShearMode::constant_volume, ShearMode::cyclic}) {
    if (name == shear_mode_name(m)) return m;
  }
  return std::nullopt;
}

void apply_scale(CaseSpec& spec, double s) {
  spec.specimen.diameter_m *= s;
  spec.specimen.height_m *= s;
  spec.measurement.sphere_radius_m *= s;
  spec.specimen.n_balls = std::max<std::int64_t>(
      1, std::llround(static_cast<double>(spec.specimen.n_balls) * s * s * s));
  spec.scale *= s;
}

}  // namespace dss
