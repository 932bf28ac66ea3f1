#include "dss/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/particles.hpp"

namespace dss {

double specimen_volume_m3(const SpecimenSpec& s) {
  return std::numbers::pi * 0.25 * s.diameter_m * s.diameter_m * s.height_m;
}

double fill_fraction(const SpecimenSpec& s) {
  const double r = 0.5 * s.ball_diameter_m;
  return static_cast<double>(s.n_balls) * 4.0 / 3.0 * std::numbers::pi * r * r * r /
         specimen_volume_m3(s);
}

std::int64_t max_balls(const SpecimenSpec& s) {
  const double r = 0.5 * s.ball_diameter_m;
  return static_cast<std::int64_t>(kMaxFillFraction * specimen_volume_m3(s) /
                                   (4.0 / 3.0 * std::numbers::pi * r * r * r));
}

double radius_multiplier(const CaseSpec& spec) {
  if (spec.generation.radius_multiplier > 0.0) return spec.generation.radius_multiplier;
  return std::max(1.0, std::cbrt(fill_fraction(spec.specimen) / kPlacementFillFraction));
}

double start_radius_m(const CaseSpec& spec) {
  const std::vector<GivenBall>& balls = spec.specimen.balls;
  if (balls.empty()) return 0.5 * spec.specimen.ball_diameter_m / radius_multiplier(spec);
  double r = balls.front().radius_m;
  for (const GivenBall& b : balls) r = std::min(r, b.radius_m);
  return r;
}

dem::MaterialTable ball_materials(const CaseSpec& spec, double friction) {
  dem::Material m;
  m.density_kg_m3 = spec.specimen.density_kg_m3();
  m.normal_stiffness_N_per_m = spec.contact.normal_stiffness_N_per_m;
  m.shear_stiffness_N_per_m = spec.contact.shear_stiffness_N_per_m;
  m.friction = friction;
  return dem::MaterialTable({m}, spec.contact.damping);
}

CaseSpec generation_stage_spec(const CaseSpec& spec) {
  CaseSpec g = spec;
  if (spec.generation.stiffness_N_per_m > 0.0) {
    g.contact.normal_stiffness_N_per_m = spec.generation.stiffness_N_per_m;
    g.contact.shear_stiffness_N_per_m = spec.generation.stiffness_N_per_m;
  }
  return g;
}

dem::CriticalTimeStep critical_time_step(const CaseSpec& spec, double ball_radius_m) {
  dem::Particles one;
  one.add(0, {}, ball_radius_m, spec.specimen.density_kg_m3(), 0);
  dem::Wall wall;
  wall.normal_stiffness_N_per_m = spec.walls.normal_stiffness_N_per_m;
  wall.shear_stiffness_N_per_m = spec.walls.shear_stiffness_N_per_m;
  return dem::assembly_time_step(one, ball_materials(spec, spec.contact.friction), {wall},
                                 dem::kDesignCoordination);
}

}  // namespace dss
