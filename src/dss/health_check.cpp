#include "dss/health_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <variant>

#include "dem/contacts.hpp"
#include "dss/apparatus.hpp"
#include "dss/simulation_failure.hpp"

namespace dss {

namespace {

const char* likely_fix(Stage stage) {
  return stage == Stage::shear ? "a smaller [shear] dt_s or a lower rate_per_s"
                               : "a smaller dt_s or a lower platen/servo speed";
}

void check_balls(const dem::Simulation& sim, Stage stage) {
  const dem::Particles& p = sim.particles();
  const auto& walls = sim.walls();
  const double z_bot = std::get<dem::PlaneWall>(walls[kBottomCap].shape).point_m.z;
  const double z_top = std::get<dem::PlaneWall>(walls[kTopCap].shape).point_m.z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3& x = p.position_m[i];
    if (!std::isfinite(x.x + x.y + x.z + p.velocity_m_s[i].x + p.velocity_m_s[i].y +
                       p.velocity_m_s[i].z)) {
      throw SimulationFailure(
          fmt::format("{} stage, step {}: ball {} has a non-finite position or velocity (numerical "
                      "instability); try {}",
                      stage_name(stage), sim.step_count(), p.id[i], likely_fix(stage)));
    }
    const double r = p.radius_m[i];
    // Past the lateral boundary by more than a radius (the cylinder: rho > R + r).
    const bool outside = walls[kLateral].contact(x, r).gap_m < -2.0 * r;
    if (x.z < z_bot - r || x.z > z_top + r || outside) {
      throw SimulationFailure(fmt::format(
          "{} stage, step {}: ball {} left the apparatus at ({:.4g}, {:.4g}, {:.4g}) mm (walls "
          "were passed through); try {}",
          stage_name(stage), sim.step_count(), p.id[i], x.x * 1e3, x.y * 1e3, x.z * 1e3,
          likely_fix(stage)));
    }
  }
}

void check_overlaps(const dem::Simulation& sim, Stage stage) {
  const dem::Particles& p = sim.particles();
  double worst = 0.0;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    worst = std::max(worst, c.overlap_m / std::min(p.radius_m[c.i], p.radius_m[c.j]));
  });
  if (worst > 0.5) {
    throw SimulationFailure(fmt::format(
        "{} stage, step {}: a contact overlaps by {:.0f} % of a ball radius (contacts too soft "
        "for the load, or unstable); try {} or a stiffer contact",
        stage_name(stage), sim.step_count(), 100.0 * worst, likely_fix(stage)));
  }
}

}  // namespace

void check_health(const dem::Simulation& sim, Stage stage) {
  check_balls(sim, stage);
  check_overlaps(sim, stage);
}

}  // namespace dss
