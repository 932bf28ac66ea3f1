#include "dss/consolidate_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "dem/diagnostics.hpp"
#include "dss/dss_run.hpp"
#include "dss/grading.hpp"
#include "dss/health_check.hpp"
#include "dss/stage_support.hpp"

namespace dss {

namespace {
constexpr std::int64_t kEquilibriumCheckEvery = 200;  // servo steps between equilibrium checks
}  // namespace

ConsolidateStage::ConsolidateStage(DssRun& run) : run_(run) {
  const ConsolidationSpec& c = run_.spec_.consolidation;
  dem::Simulation& sim = *run_.sim_;
  run_.set_stage_materials(run_.spec_.contact.friction);
  set_wall_friction(sim, c.wall_friction, c.wall_friction, run_.spec_.walls.rolling_friction);
  sim.set_time_step(c.dt_s);
  // Normal dashpot of one ball-cap contact, c = 2 beta_n sqrt(m k) (the cap counts as rigid;
  // Hertz-Mindlin: its factor, cap_dashpot()), with a ball's sqrt(m) as contact_root_mass gives it.
  run_.wall_dashpot_ = wall_dashpot_factor(
      std::as_const(sim), sim.walls()[kTopCap], false,
      contact_root_mass(std::as_const(sim).particles(), run_.spec_.specimen.graded()));
}

void ConsolidateStage::run() {
  if (run_.pos_.phase <= 1) close_platens();
  servo_to_equilibrium();
  finish();
}

void ConsolidateStage::sample_if_due(std::int64_t steps) {
  if (steps % run_.spec_.consolidation.sample_every_steps != 0) return;
  check_health(*run_.sim_, Stage::consolidate);
  run_.record(run_.take_sample(Stage::consolidate));
}

void ConsolidateStage::close_platens() {
  const ConsolidationSpec& c = run_.spec_.consolidation;
  RunPosition& pos = run_.pos_;
  dem::Simulation& sim = *run_.sim_;
  const double target = c.sigma_zz_Pa;
  if (pos.phase == 0) {
    cap_plane(sim, kTopCap).velocity_m_s = {0.0, 0.0, -c.platen_speed_m_s};
    cap_plane(sim, kBottomCap).velocity_m_s = {0.0, 0.0, c.platen_speed_m_s};
    pos.phase = 1;
    pos.phase_steps = 0;
  }
  const double d_max = largest_diameter_m(run_.spec_.specimen);
  for (;;) {
    sim.step();
    const std::int64_t steps = ++pos.phase_steps;
    const BoundaryReadings b = read_boundary(sim, run_.cap_area_m2_, run_.radius_m_);
    if (b.sigma_zz_Pa >= target) break;
    sample_if_due(steps);
    if (steps % kProgressEvery == 0) {
      run_.progress(Stage::consolidate, 0.5 * b.sigma_zz_Pa / target,
                    fmt::format("closing, sigma_zz {:.1f} kPa, height {:.3f} mm",
                                b.sigma_zz_Pa / kPa, b.height_m * 1e3));
    }
    if (b.height_m < 2.0 * d_max) {
      throw SimulationFailure(fmt::format(
          "consolidate stage, step {}: the caps closed to {:.3g} mm without reaching {} kPa; the "
          "contacts are too soft for the target stress; try a higher [contact] stiffness_N_per_m "
          "or a lower [consolidation] sigma_zz_kPa",
          sim.step_count(), b.height_m * 1e3, target / kPa));
    }
    run_.safe_point();
  }
  run_.record(run_.take_sample(Stage::consolidate));
  run_.observer_.on_message(
      fmt::format("consolidate: target {} kPa reached by the platens after {} steps", target / kPa,
                  pos.phase_steps));
  pos.phase = 2;
  pos.phase_steps = 0;
  pos.equilibrium = false;
  pos.unbalanced_ratio = 1.0;
}

void ConsolidateStage::servo_caps(const BoundaryReadings& b) {
  const ConsolidationSpec& c = run_.spec_.consolidation;
  dem::Simulation& sim = *run_.sim_;
  const auto& walls = sim.walls();
  const dem::ContactModel model = run_.spec_.contact.model;
  const dem::WallLoad &top = walls[kTopCap].load, &bottom = walls[kBottomCap].load;
  const double v_top =
      servo_speed(top, b.sigma_top_Pa, c.sigma_zz_Pa, run_.cap_area_m2_, c.dt_s, c.servo_alpha,
                  c.servo_max_speed_m_s, cap_dashpot(run_.wall_dashpot_, model, top));
  const double v_bot = servo_speed(bottom, b.sigma_bottom_Pa, c.sigma_zz_Pa, run_.cap_area_m2_,
                                   c.dt_s, c.servo_alpha, c.servo_max_speed_m_s,
                                   cap_dashpot(run_.wall_dashpot_, model, bottom));
  cap_plane(sim, kTopCap).velocity_m_s = {0.0, 0.0, v_top};
  cap_plane(sim, kBottomCap).velocity_m_s = {0.0, 0.0, -v_bot};
}

bool ConsolidateStage::at_equilibrium() {
  const ConsolidationSpec& c = run_.spec_.consolidation;
  const BoundaryReadings now = read_boundary(*run_.sim_, run_.cap_area_m2_, run_.radius_m_);
  run_.pos_.unbalanced_ratio = dem::unbalanced_force_ratio(*run_.sim_);
  const bool stress_ok = std::abs(now.sigma_top_Pa - c.sigma_zz_Pa) < c.sigma_tolerance_Pa &&
                         std::abs(now.sigma_bottom_Pa - c.sigma_zz_Pa) < c.sigma_tolerance_Pa;
  return stress_ok && run_.pos_.unbalanced_ratio < c.unbalanced_ratio_tolerance;
}

void ConsolidateStage::servo_to_equilibrium() {
  const ConsolidationSpec& c = run_.spec_.consolidation;
  RunPosition& pos = run_.pos_;
  while (!pos.equilibrium && pos.phase_steps < c.equilibrium_max_steps) {
    const BoundaryReadings b = read_boundary(*run_.sim_, run_.cap_area_m2_, run_.radius_m_);
    servo_caps(b);
    run_.sim_->step();
    const std::int64_t servo_steps = ++pos.phase_steps;
    if (servo_steps % kEquilibriumCheckEvery == 0 && at_equilibrium()) {
      pos.equilibrium = true;
      break;
    }
    sample_if_due(servo_steps);
    if (servo_steps % kProgressEvery == 0) {
      run_.progress(Stage::consolidate,
                    0.5 + 0.5 * static_cast<double>(servo_steps) / c.equilibrium_max_steps,
                    fmt::format("servo, sigma_zz {:.2f} kPa, unbalanced {:.2g}",
                                b.sigma_zz_Pa / kPa, pos.unbalanced_ratio));
    }
    run_.safe_point();
  }
}

void ConsolidateStage::finish() {
  dem::Simulation& sim = *run_.sim_;
  cap_plane(sim, kTopCap).velocity_m_s = {};
  cap_plane(sim, kBottomCap).velocity_m_s = {};
  check_health(sim, Stage::consolidate);
  const Sample end = run_.take_sample(Stage::consolidate);
  run_.record(end);

  ConsolidationResult& r = run_.consolidation_;
  r.e_c = end.void_ratio;
  r.e_c_global = end.void_ratio_global;
  r.sigma_zz_c_Pa = end.sigma_zz_ms_Pa;
  r.sigma_zz_caps_Pa = end.sigma_zz_Pa;
  r.k0 = end.k_ms;
  r.k0_wall = end.k_wall;
  r.height_m = end.height_m;
  r.unbalanced_ratio = end.unbalanced_ratio;
  r.equilibrium_reached = run_.pos_.equilibrium;
  r.sigma1_angle_rad = end.sigma1_angle_rad;
  r.fabric_angle_rad = end.fabric_angle_rad;
  run_.observer_.on_message(fmt::format(
      "consolidate: {} after {} servo steps: caps {:.2f} kPa (top {:.2f}, bottom {:.2f}), sphere "
      "sigma_zz {:.2f} kPa, e_c {:.4f} (global {:.4f}), k0 {:.3f} (wall {:.3f}), height {:.4f} mm, "
      "unbalanced ratio {:.2g}",
      r.equilibrium_reached ? "equilibrium" : "NO equilibrium within equilibrium_max_steps",
      run_.pos_.phase_steps, end.sigma_zz_Pa / kPa, end.sigma_top_Pa / kPa,
      end.sigma_bottom_Pa / kPa, end.sigma_zz_ms_Pa / kPa, end.void_ratio, end.void_ratio_global,
      end.k_ms, end.k_wall, end.height_m * 1e3, end.unbalanced_ratio));
  // Caps that end above the height the balls were grown in did not compress the specimen: growth
  // pressed the balls into the walls beyond the target, and the servo opened the caps to relieve
  // it. Such a specimen's k0 and fabric are those of growth (docs/VALIDATION.md, "Half scale").
  const double grown_height_m = run_.initial_height_m_;  // radius expansion: [specimen] height
  if (run_.spec_.generation.method == GenerationMethod::pluviation) {
    if (end.height_m > grown_height_m * (1.0 + 1e-6)) {
      run_.observer_.on_message(fmt::format(
          "consolidate: warning: the caps opened to {:.4f} mm, above the {:.4f} mm the levelled "
          "specimen filled: it was pressed beyond {} kPa as it settled",
          end.height_m * 1e3, grown_height_m * 1e3, run_.spec_.consolidation.sigma_zz_Pa / kPa));
    }
  } else if (end.height_m > grown_height_m * (1.0 + 1e-6)) {
    run_.observer_.on_message(fmt::format(
        "consolidate: warning: the caps opened to {:.4f} mm, above the {:.4f} mm the balls were "
        "grown in: the specimen is over-filled (growth pressed it into the walls beyond {} kPa); "
        "fewer balls ([specimen] n_balls) give a specimen that the caps compress",
        end.height_m * 1e3, grown_height_m * 1e3, run_.spec_.consolidation.sigma_zz_Pa / kPa));
  }
  const std::vector<double>& snapshots = run_.spec_.output.snapshot_gamma;
  if (std::find(snapshots.begin(), snapshots.end(), 0.0) != snapshots.end()) {
    run_.observer_.on_snapshot(sim, 0.0);
  }
  run_.next_stage(Stage::shear);
}

}  // namespace dss
