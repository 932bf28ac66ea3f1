#include "dss/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/particles.hpp"
#include "dss/grading.hpp"

namespace dss {

double specimen_volume_m3(const SpecimenSpec& s) {
  return std::numbers::pi * 0.25 * s.diameter_m * s.diameter_m * s.height_m;
}

namespace {
// A ball's mean final volume: a single size's, or the grading's mean by number (the drawn
// balls' own differs from it by about one ball's share, grading.hpp).
double ball_volume_m3(const SpecimenSpec& s) {
  if (s.graded()) return mean_ball_volume_m3(s);
  const double r = 0.5 * s.ball_diameter_m;
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
}  // namespace

double fill_fraction(const SpecimenSpec& s) {
  if (s.graded() && !s.balls.empty()) {
    double v = 0.0;  // a given graded specimen: its balls are at their final radii
    for (const GivenBall& b : s.balls) v += 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius_m, 3);
    return v / specimen_volume_m3(s);
  }
  if (s.graded()) {
    return static_cast<double>(s.n_balls) * ball_volume_m3(s) / specimen_volume_m3(s);
  }
  const double r = 0.5 * s.ball_diameter_m;  // as before gradings, to the bit
  return static_cast<double>(s.n_balls) * 4.0 / 3.0 * std::numbers::pi * r * r * r /
         specimen_volume_m3(s);
}

std::int64_t max_balls(const SpecimenSpec& s) {
  return static_cast<std::int64_t>(kMaxFillFraction * specimen_volume_m3(s) / ball_volume_m3(s));
}

double radius_multiplier(const CaseSpec& spec) {
  if (spec.generation.radius_multiplier > 0.0) return spec.generation.radius_multiplier;
  return std::max(1.0, std::cbrt(fill_fraction(spec.specimen) / kPlacementFillFraction));
}

double start_radius_m(const CaseSpec& spec) {
  const std::vector<GivenBall>& balls = spec.specimen.balls;
  if (balls.empty()) return 0.5 * smallest_diameter_m(spec.specimen) / radius_multiplier(spec);
  double r = balls.front().radius_m;
  for (const GivenBall& b : balls) r = std::min(r, b.radius_m);
  return r;
}

double growth_target_radius_m(const CaseSpec& spec, double placement_radius_m) {
  if (spec.specimen.graded() && spec.specimen.balls.empty()) {
    return placement_radius_m * radius_multiplier(spec);
  }
  return 0.5 * spec.specimen.ball_diameter_m;
}

double neighbour_skin_m(const SpecimenSpec& s) {
  if (!s.graded()) return 0.1 * s.ball_diameter_m;
  return 0.1 * 2.0 * final_smallest_radius_m(s);
}

dem::MaterialTable ball_materials(const CaseSpec& spec, double friction, double rolling_friction) {
  const ContactSpec& c = spec.contact;
  dem::Material m;
  m.density_kg_m3 = spec.specimen.density_kg_m3();
  m.normal_stiffness_N_per_m = c.normal_stiffness_N_per_m;
  m.shear_stiffness_N_per_m = c.shear_stiffness_N_per_m;
  m.friction = friction;
  m.youngs_modulus_Pa = c.youngs_modulus_Pa;
  m.poisson_ratio = c.poisson_ratio;
  m.restitution = c.restitution;
  m.rolling_friction = rolling_friction;
  m.rolling_damping_ratio = c.rolling_damping_ratio;
  return dem::MaterialTable({m}, c.damping, {c.coulomb_normal, c.shear_rotation, c.model});
}

double expected_overlap_ratio(const CaseSpec& spec) {
  // The ratio is the same for every size (a force ~ d^2 on R* ~ d gives delta ~ d), so a graded
  // specimen's smallest grains, which set the time steps, stand for all of them.
  const SpecimenSpec& s = spec.specimen;
  const double d = s.graded() ? 2.0 * final_smallest_radius_m(s) : s.ball_diameter_m;
  const double force = std::numbers::pi * d * d * spec.consolidation.sigma_zz_Pa;
  const dem::MaterialTable mt = ball_materials(spec, spec.contact.friction, 0.0);
  const double e_star = dem::effective_youngs_modulus(mt.material(0), mt.material(0));
  return dem::hertz_overlap_ratio(force, e_star, 0.25 * d);
}

CaseSpec generation_stage_spec(const CaseSpec& spec) {
  CaseSpec g = spec;
  if (spec.generation.stiffness_N_per_m > 0.0) {
    g.contact.normal_stiffness_N_per_m = spec.generation.stiffness_N_per_m;
    g.contact.shear_stiffness_N_per_m = spec.generation.stiffness_N_per_m;
  }
  return g;
}

CaseSpec pluviation_stage_spec(const CaseSpec& spec) {
  CaseSpec p = spec;
  if (spec.contact.model != dem::ContactModel::hertz_mindlin) return p;
  // A head-on impact of two of the smallest balls at the speed of a fall from the hopper to the
  // bottom cap: the largest Hertzian overlap, delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), and
  // its force (4/3) E* sqrt(R*) delta^(3/2), as the target stress that gives it.
  const double d = smallest_diameter_m(spec.specimen);
  const double v2 = 2.0 * 9.81 * (spec.generation.drop_height_m + spec.specimen.height_m);
  const double m_star = 0.5 * spec.specimen.density_kg_m3() * std::numbers::pi / 6.0 * d * d * d;
  const dem::MaterialTable mt = ball_materials(spec, spec.contact.friction, 0.0);
  const double e_star = dem::effective_youngs_modulus(mt.material(0), mt.material(0));
  const double root_r = std::sqrt(0.25 * d);
  const double delta = std::pow(15.0 * m_star * v2 / (16.0 * e_star * root_r), 0.4);
  const double force = 4.0 / 3.0 * e_star * root_r * std::pow(delta, 1.5);
  p.consolidation.sigma_zz_Pa =
      std::max(spec.consolidation.sigma_zz_Pa, force / (std::numbers::pi * d * d));
  return p;
}

namespace {
// The lightest ball of the stage and the case's wall: all the bounds need.
struct OneBall {
  dem::Particles ball;
  dem::Wall wall;
  OneBall(const CaseSpec& spec, double ball_radius_m) {
    ball.add(0, {}, ball_radius_m, spec.specimen.density_kg_m3(), 0);
    wall.normal_stiffness_N_per_m = spec.walls.normal_stiffness_N_per_m;
    wall.shear_stiffness_N_per_m = spec.walls.shear_stiffness_N_per_m;
    wall.youngs_modulus_Pa = spec.walls.youngs_modulus_Pa;
    wall.poisson_ratio = spec.walls.poisson_ratio;
    wall.restitution = spec.walls.restitution;
  }
};
}  // namespace

dem::CriticalTimeStep critical_time_step(const CaseSpec& spec, double ball_radius_m) {
  const OneBall one(spec, ball_radius_m);
  return dem::assembly_time_step(one.ball, ball_materials(spec, spec.contact.friction, 0.0),
                                 {one.wall}, dem::kDesignCoordination,
                                 expected_overlap_ratio(spec));
}

dem::CriticalTimeStep single_contact_time_step(const CaseSpec& spec, double ball_radius_m) {
  const OneBall one(spec, ball_radius_m);
  return dem::critical_time_step(one.ball, ball_materials(spec, spec.contact.friction, 0.0),
                                 {one.wall}, expected_overlap_ratio(spec));
}

double rayleigh_time_step(const CaseSpec& spec, double ball_radius_m) {
  const OneBall one(spec, ball_radius_m);
  return dem::rayleigh_time_step(one.ball, ball_materials(spec, spec.contact.friction, 0.0));
}

namespace {
dem::CriticalTimeStep measured_limit(const CaseSpec& spec, double ball_radius_m) {
  const OneBall one(spec, ball_radius_m);
  dem::CriticalTimeStep c =
      dem::assembly_time_step(one.ball, ball_materials(spec, spec.contact.friction, 0.0),
                              {one.wall}, kMeasuredCoordination, expected_overlap_ratio(spec));
  c.mode = "measured limit of a consolidated specimen";
  return c;
}
}  // namespace

double final_smallest_radius_m(const SpecimenSpec& s) {
  if (s.graded() && !s.balls.empty()) {
    double r = s.balls.front().radius_m;
    for (const GivenBall& b : s.balls) r = std::min(r, b.radius_m);
    return r;
  }
  return 0.5 * smallest_diameter_m(s);
}

std::vector<StageTimeStep> stage_time_steps(const CaseSpec& spec) {
  const double r = final_smallest_radius_m(spec.specimen);
  const CaseSpec g = generation_stage_spec(spec);
  const double rg = start_radius_m(spec);  // the placement radius, or a given ball's smallest
  const dem::CriticalTimeStep pair = single_contact_time_step(g, rg), dense = measured_limit(g, r);
  // Consolidation and shear share one ball radius and one contact law: the same three bounds.
  const dem::CriticalTimeStep assembly = critical_time_step(spec, r),
                              measured = measured_limit(spec, r),
                              single = single_contact_time_step(spec, r);
  if (spec.generation.method == GenerationMethod::pluviation) {
    // The balls rain at their final radii with the case's contacts: consolidation's bounds, but
    // Hertzian contacts as stiff as the drop's impacts make them (pluviation_stage_spec).
    const CaseSpec p = pluviation_stage_spec(spec);
    return {{"generation", spec.generation.dt_s, critical_time_step(p, r), measured_limit(p, r),
             single_contact_time_step(p, r)},
            {"consolidation", spec.consolidation.dt_s, assembly, measured, single},
            {"shear", spec.shear.dt_s, assembly, measured, single}};
  }
  return {{"generation", spec.generation.dt_s, critical_time_step(g, rg),
           pair.dt_s < dense.dt_s ? pair : dense, pair},
          {"consolidation", spec.consolidation.dt_s, assembly, measured, single},
          {"shear", spec.shear.dt_s, assembly, measured, single}};
}

}  // namespace dss
