#include "dss/dss_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "dem/contacts.hpp"
#include "dem/diagnostics.hpp"
#include "dem/time_step.hpp"
#include "dss/apparatus.hpp"
#include "dss/cyclic.hpp"
#include "dss/feasibility.hpp"
#include "dss/measurement_sphere.hpp"
#include "dss/specimen.hpp"

namespace dss {

namespace {
constexpr double kPa = 1.0e3;
constexpr int kProgressEvery = 256;  // steps between progress callbacks

double mean_speed(const dem::Particles& p) {
  double s = 0.0;
  for (const dem::Vec3& v : p.velocity_m_s) s += dem::norm(v);
  return p.size() ? s / static_cast<double>(p.size()) : 0.0;
}

dem::PlaneWall& plane(dem::Simulation& sim, std::size_t w) {
  return std::get<dem::PlaneWall>(sim.walls()[w].shape);
}
}  // namespace

DssRun::DssRun(CaseSpec spec, RunObserver& observer) : spec_(std::move(spec)), observer_(observer) {
  radius_m_ = 0.5 * spec_.specimen.diameter_m;
  cap_area_m2_ = std::numbers::pi * radius_m_ * radius_m_;
  initial_height_m_ = height_ref_m_ = spec_.specimen.height_m;
}

DssRun::DssRun(CaseSpec spec, RunObserver& observer, RunState st,
               std::unique_ptr<dem::Simulation> sim)
    : spec_(std::move(spec)), observer_(observer), sim_(std::move(sim)) {
  consolidation_ = st.consolidation;
  samples_ = std::move(st.samples);
  cap_area_m2_ = st.cap_area_m2;
  radius_m_ = st.radius_m;
  initial_height_m_ = st.initial_height_m;
  height_ref_m_ = st.height_ref_m;
  solid_volume_m3_ = st.solid_volume_m3;
  wall_dashpot_ = st.wall_dashpot;
  servo_max_error_Pa_ = st.servo_max_error_Pa;
  servo_outside_ = st.servo_outside;
  pos_ = st.position;
  shear_state_ = st.shear;
}

DssRun::~DssRun() = default;

RunState DssRun::state() const {
  RunState st;
  st.position = pos_;
  st.consolidation = consolidation_;
  st.samples = samples_;
  st.cap_area_m2 = cap_area_m2_;
  st.radius_m = radius_m_;
  st.initial_height_m = initial_height_m_;
  st.height_ref_m = height_ref_m_;
  st.solid_volume_m3 = solid_volume_m3_;
  st.wall_dashpot = wall_dashpot_;
  st.servo_max_error_Pa = servo_max_error_Pa_;
  st.servo_outside = servo_outside_;
  st.shear = shear_state_;
  return st;
}

void DssRun::next_stage(Stage stage) {
  const RunPosition done = pos_;
  pos_ = RunPosition{};
  pos_.stage = stage;
  pos_.placement_radius_m = done.placement_radius_m;
  pos_.finished = stage == done.stage;  // the last stage names itself: the run is over
  safe_point(true);
}

void DssRun::set_stage_materials(double ball_friction) {
  sim_->set_materials(ball_materials(spec_, ball_friction));
}

void DssRun::progress(Stage stage, double fraction, const std::string& detail) {
  observer_.on_progress({stage, std::clamp(fraction, 0.0, 1.0), detail, sim_->step_count()});
}

Sample DssRun::take_sample(Stage stage) {
  const dem::Simulation& sim = *sim_;
  const BoundaryReadings b = read_boundary(sim, cap_area_m2_, radius_m_);
  const SphereMeasurement ms = measure_sphere(sim, {}, spec_.measurement.sphere_radius_m);
  Sample s;
  s.stage = stage;
  s.step = sim.step_count();
  s.time_s = sim.time_s();
  s.gamma = stage == Stage::shear ? std::tan(b.tilt_rad) : 0.0;
  s.tau_xz_Pa = b.tau_xz_Pa;
  s.sigma_zz_Pa = b.sigma_zz_Pa;
  s.stress_ratio = b.sigma_zz_Pa > 0.0 ? b.tau_xz_Pa / b.sigma_zz_Pa : 0.0;
  s.eps_v = (height_ref_m_ - b.height_m) / height_ref_m_;
  s.void_ratio = ms.void_ratio();
  s.sigma_xx_ms_Pa = ms.stress_Pa[0][0];
  s.sigma_yy_ms_Pa = ms.stress_Pa[1][1];
  s.sigma_zz_ms_Pa = ms.stress_Pa[2][2];
  s.tau_xz_ms_Pa = ms.stress_Pa[0][2];
  s.k_ms = s.sigma_zz_ms_Pa > 0.0 ? s.sigma_xx_ms_Pa / s.sigma_zz_ms_Pa : 0.0;
  s.k_wall = b.sigma_zz_Pa > 0.0 ? b.lateral_pressure_Pa / b.sigma_zz_Pa : 0.0;
  s.coordination = dem::contact_counts(sim).coordination();
  s.unbalanced_ratio = dem::unbalanced_force_ratio(sim);
  s.sigma_top_Pa = b.sigma_top_Pa;
  s.sigma_bottom_Pa = b.sigma_bottom_Pa;
  s.lateral_pressure_Pa = b.lateral_pressure_Pa;
  s.height_m = b.height_m;
  s.void_ratio_global = b.volume_m3 / solid_volume_m3_ - 1.0;
  s.kinetic_energy_J = dem::energies(sim).kinetic_J;
  if (stage == Stage::shear) {
    const ShearState& st = shear_state_;
    if (!shear_drained_) {
      // Constant volume: what the caps lost of sigma'_zz0 is what pore water would carry.
      s.delta_u_Pa = st.sigma_zz_0_Pa - b.sigma_zz_Pa;
      s.r_u = st.sigma_zz_0_Pa > 0.0 ? s.delta_u_Pa / st.sigma_zz_0_Pa : 0.0;
    }
    s.cycles = st.cycles;
    s.tau_target_Pa = st.tau_target_Pa;
  }
  return s;
}

void DssRun::record(const Sample& s) {
  samples_.push_back(s);
  observer_.on_sample(s);
}

void DssRun::check_health(Stage stage) const {
  const dem::Particles& p = std::as_const(*sim_).particles();
  const auto& walls = sim_->walls();
  const double z_bot = std::get<dem::PlaneWall>(walls[kBottomCap].shape).point_m.z;
  const double z_top = std::get<dem::PlaneWall>(walls[kTopCap].shape).point_m.z;
  const char* fix = stage == Stage::shear ? "a smaller [shear] dt_s or a lower rate_per_s"
                                          : "a smaller dt_s or a lower platen/servo speed";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3& x = p.position_m[i];
    if (!std::isfinite(x.x + x.y + x.z + p.velocity_m_s[i].x + p.velocity_m_s[i].y +
                       p.velocity_m_s[i].z)) {
      throw SimulationFailure(
          fmt::format("{} stage, step {}: ball {} has a non-finite position or velocity (numerical "
                      "instability); try {}",
                      stage_name(stage), sim_->step_count(), p.id[i], fix));
    }
    const double r = p.radius_m[i];
    // Past the lateral boundary by more than a radius (the cylinder: rho > R + r).
    const bool outside = walls[kLateral].contact(x, r).gap_m < -2.0 * r;
    if (x.z < z_bot - r || x.z > z_top + r || outside) {
      throw SimulationFailure(fmt::format(
          "{} stage, step {}: ball {} left the apparatus at ({:.4g}, {:.4g}, {:.4g}) mm (walls "
          "were passed through); try {}",
          stage_name(stage), sim_->step_count(), p.id[i], x.x * 1e3, x.y * 1e3, x.z * 1e3, fix));
    }
  }
  double worst = 0.0;
  dem::for_each_ball_contact(*sim_, [&](const dem::BallContactView& c) {
    worst = std::max(worst, c.overlap_m / std::min(p.radius_m[c.i], p.radius_m[c.j]));
  });
  if (worst > 0.5) {
    throw SimulationFailure(fmt::format(
        "{} stage, step {}: a contact overlaps by {:.0f} % of a ball radius (contacts too soft "
        "for the load, or unstable); try {} or a stiffer contact",
        stage_name(stage), sim_->step_count(), 100.0 * worst, fix));
  }
}

void DssRun::generate() {
  const GenerationSpec& g = spec_.generation;
  const double r_final = 0.5 * spec_.specimen.ball_diameter_m;
  if (pos_.phase == 0) {
    dem::Particles balls = place_balls(spec_);
    const double r0 = balls.radius_m.empty() ? r_final : balls.radius_m[0];
    solid_volume_m3_ = static_cast<double>(balls.size()) * 4.0 / 3.0 * std::numbers::pi * r_final *
                       r_final * r_final;
    dem::SimulationSettings settings;
    settings.dt_s = spec_.generation.dt_s;
    settings.skin_m = 0.1 * spec_.specimen.ball_diameter_m;
    const CaseSpec generation_spec = generation_stage_spec(spec_);
    sim_ = std::make_unique<dem::Simulation>(
        std::move(balls), ball_materials(generation_spec, spec_.generation.friction),
        make_apparatus(spec_), settings);
    const dem::CriticalTimeStep crit = critical_time_step(generation_spec, r0);
    observer_.on_message(fmt::format(
        "generate: {} balls placed at radius {:.4f} mm (multiplier {:.4f}), fill fraction at the "
        "final radius {:.4f}; dt {:.3g} s = {:.3f} x critical {:.3g} s ({})",
        std::as_const(*sim_).particles().size(), r0 * 1e3, r_final / r0,
        fill_fraction(spec_.specimen), settings.dt_s, settings.dt_s / crit.dt_s, crit.dt_s,
        crit.mode));
    record(take_sample(Stage::generate));
    pos_.phase = 1;
    pos_.phase_steps = 0;
    pos_.placement_radius_m = pos_.radius_now_m = r0;
  }
  const double r0 = pos_.placement_radius_m;
  const std::int64_t total = g.growth_steps + g.settle_max_steps;
  if (pos_.phase == 1) {
    while (pos_.phase_steps < g.growth_steps) {
      const std::int64_t s = ++pos_.phase_steps;
      // Linear growth of the radius from r0 to r_final.
      const double r_next =
          r0 + (r_final - r0) * static_cast<double>(s) / static_cast<double>(g.growth_steps);
      sim_->scale_radii(r_next / pos_.radius_now_m);
      pos_.radius_now_m = r_next;
      sim_->step();
      if (s % g.sample_every_steps == 0) {
        check_health(Stage::generate);
        record(take_sample(Stage::generate));
      }
      if (s % kProgressEvery == 0) {
        progress(Stage::generate, static_cast<double>(s) / total,
                 fmt::format("radius {:.4f} mm", r_next * 1e3));
      }
      safe_point();
    }
    pos_.phase = 2;
    pos_.phase_steps = 0;
    pos_.mean_speed_m_s = mean_speed(std::as_const(*sim_).particles());
  }
  // Growth pushes the balls apart at about the growth speed of the radius, and in a loose specimen
  // (no gravity) such a gas only cools through rare collisions. Settling therefore calms the
  // specimen as PFC's CALM does: every kCalmEvery steps the velocities and spins are zeroed, until
  // the mean speed reached in kCalmEvery steps is below the case's threshold.
  constexpr std::int64_t kCalmEvery = 100;
  while (pos_.phase_steps < g.settle_max_steps) {
    const std::int64_t settled = pos_.phase_steps;
    if (settled % kCalmEvery == 0) {
      if (settled > 0) {
        pos_.mean_speed_m_s = mean_speed(std::as_const(*sim_).particles());
        if (pos_.mean_speed_m_s < g.settle_speed_m_s) break;
      }
      dem::Particles& p = sim_->particles();
      std::fill(p.velocity_m_s.begin(), p.velocity_m_s.end(), dem::Vec3{});
      std::fill(p.spin_rad_s.begin(), p.spin_rad_s.end(), dem::Vec3{});
    }
    sim_->step();
    ++pos_.phase_steps;
    if ((settled + 1) % g.sample_every_steps == 0) {
      check_health(Stage::generate);
      record(take_sample(Stage::generate));
    }
    if ((settled + 1) % kProgressEvery == 0) {
      progress(Stage::generate, static_cast<double>(g.growth_steps + settled) / total,
               fmt::format("settling, mean speed {:.3g} mm/s", pos_.mean_speed_m_s * 1e3));
    }
    safe_point();
  }
  const double speed = pos_.mean_speed_m_s;
  check_health(Stage::generate);
  record(take_sample(Stage::generate));
  observer_.on_message(fmt::format(
      "generate: grown in {} steps, settled in {} steps to a mean speed {:.3g} mm/s{}",
      g.growth_steps, pos_.phase_steps, speed * 1e3,
      speed > g.settle_speed_m_s ? " (settle_max_steps reached before settle_speed_mm_per_s)"
                                 : ""));
  next_stage(Stage::consolidate);
}

void DssRun::consolidate() {
  const ConsolidationSpec& c = spec_.consolidation;
  set_stage_materials(spec_.contact.friction);
  set_wall_friction(*sim_, c.wall_friction, c.wall_friction);
  sim_->set_time_step(c.dt_s);
  const double target = c.sigma_zz_Pa;
  const double dt = c.dt_s;
  {
    // Normal dashpot of one ball-cap contact, c = 2 beta_n sqrt(m k) (the cap counts as rigid).
    const dem::PairConstants pc = sim_->materials().wall_pair(
        0, spec_.walls.normal_stiffness_N_per_m, spec_.walls.shear_stiffness_N_per_m, 0.0);
    wall_dashpot_ = pc.dashpot_n * std::sqrt(std::as_const(*sim_).particles().mass_kg[0]);
  }

  // Phase 1: both caps close at the platen speed until the mean cap stress reaches the target.
  if (pos_.phase == 0) {
    plane(*sim_, kTopCap).velocity_m_s = {0.0, 0.0, -c.platen_speed_m_s};
    plane(*sim_, kBottomCap).velocity_m_s = {0.0, 0.0, c.platen_speed_m_s};
    pos_.phase = 1;
    pos_.phase_steps = 0;
  }
  if (pos_.phase == 1) {
    for (;;) {
      sim_->step();
      const std::int64_t steps = ++pos_.phase_steps;
      const BoundaryReadings b = read_boundary(*sim_, cap_area_m2_, radius_m_);
      if (b.sigma_zz_Pa >= target) break;
      if (steps % c.sample_every_steps == 0) {
        check_health(Stage::consolidate);
        record(take_sample(Stage::consolidate));
      }
      if (steps % kProgressEvery == 0) {
        progress(Stage::consolidate, 0.5 * b.sigma_zz_Pa / target,
                 fmt::format("closing, sigma_zz {:.1f} kPa, height {:.3f} mm", b.sigma_zz_Pa / kPa,
                             b.height_m * 1e3));
      }
      if (b.height_m < 2.0 * spec_.specimen.ball_diameter_m) {
        throw SimulationFailure(fmt::format(
            "consolidate stage, step {}: the caps closed to {:.3g} mm without reaching {} kPa; the "
            "contacts are too soft for the target stress; try a higher [contact] stiffness_N_per_m "
            "or a "
            "lower [consolidation] sigma_zz_kPa",
            sim_->step_count(), b.height_m * 1e3, target / kPa));
      }
      safe_point();
    }
    record(take_sample(Stage::consolidate));
    observer_.on_message(
        fmt::format("consolidate: target {} kPa reached by the platens after {} steps",
                    target / kPa, pos_.phase_steps));
    pos_.phase = 2;
    pos_.phase_steps = 0;
    pos_.equilibrium = false;
    pos_.unbalanced_ratio = 1.0;
  }

  // Phase 2: servo each cap on its own stress until equilibrium.
  bool& equilibrium = pos_.equilibrium;
  double& unbalanced = pos_.unbalanced_ratio;
  while (!equilibrium && pos_.phase_steps < c.equilibrium_max_steps) {
    const BoundaryReadings b = read_boundary(*sim_, cap_area_m2_, radius_m_);
    const auto& walls = sim_->walls();
    const double v_top = servo_speed(walls[kTopCap].load, b.sigma_top_Pa, target, cap_area_m2_, dt,
                                     c.servo_alpha, c.servo_max_speed_m_s, wall_dashpot_);
    const double v_bot =
        servo_speed(walls[kBottomCap].load, b.sigma_bottom_Pa, target, cap_area_m2_, dt,
                    c.servo_alpha, c.servo_max_speed_m_s, wall_dashpot_);
    plane(*sim_, kTopCap).velocity_m_s = {0.0, 0.0, v_top};
    plane(*sim_, kBottomCap).velocity_m_s = {0.0, 0.0, -v_bot};
    sim_->step();
    const std::int64_t servo_steps = ++pos_.phase_steps;
    if (servo_steps % 200 == 0) {
      const BoundaryReadings now = read_boundary(*sim_, cap_area_m2_, radius_m_);
      unbalanced = dem::unbalanced_force_ratio(*sim_);
      const bool stress_ok = std::abs(now.sigma_top_Pa - target) < c.sigma_tolerance_Pa &&
                             std::abs(now.sigma_bottom_Pa - target) < c.sigma_tolerance_Pa;
      if (stress_ok && unbalanced < c.unbalanced_ratio_tolerance) {
        equilibrium = true;
        break;
      }
    }
    if (servo_steps % c.sample_every_steps == 0) {
      check_health(Stage::consolidate);
      record(take_sample(Stage::consolidate));
    }
    if (servo_steps % kProgressEvery == 0) {
      progress(Stage::consolidate,
               0.5 + 0.5 * static_cast<double>(servo_steps) / c.equilibrium_max_steps,
               fmt::format("servo, sigma_zz {:.2f} kPa, unbalanced {:.2g}", b.sigma_zz_Pa / kPa,
                           unbalanced));
    }
    safe_point();
  }
  plane(*sim_, kTopCap).velocity_m_s = {};
  plane(*sim_, kBottomCap).velocity_m_s = {};
  check_health(Stage::consolidate);
  const Sample end = take_sample(Stage::consolidate);
  record(end);

  consolidation_.e_c = end.void_ratio;
  consolidation_.e_c_global = end.void_ratio_global;
  consolidation_.sigma_zz_c_Pa = end.sigma_zz_ms_Pa;
  consolidation_.sigma_zz_caps_Pa = end.sigma_zz_Pa;
  consolidation_.k0 = end.k_ms;
  consolidation_.k0_wall = end.k_wall;
  consolidation_.height_m = end.height_m;
  consolidation_.unbalanced_ratio = end.unbalanced_ratio;
  consolidation_.equilibrium_reached = equilibrium;
  observer_.on_message(fmt::format(
      "consolidate: {} after {} servo steps: caps {:.2f} kPa (top {:.2f}, bottom {:.2f}), sphere "
      "sigma_zz {:.2f} kPa, e_c {:.4f} (global {:.4f}), k0 {:.3f} (wall {:.3f}), height {:.4f} mm, "
      "unbalanced ratio {:.2g}",
      equilibrium ? "equilibrium" : "NO equilibrium within equilibrium_max_steps", pos_.phase_steps,
      end.sigma_zz_Pa / kPa, end.sigma_top_Pa / kPa, end.sigma_bottom_Pa / kPa,
      end.sigma_zz_ms_Pa / kPa, end.void_ratio, end.void_ratio_global, end.k_ms, end.k_wall,
      end.height_m * 1e3, end.unbalanced_ratio));
  if (std::find(spec_.output.snapshot_gamma.begin(), spec_.output.snapshot_gamma.end(), 0.0) !=
      spec_.output.snapshot_gamma.end()) {
    observer_.on_snapshot(*sim_, 0.0);
  }
  next_stage(Stage::shear);
}

void DssRun::shear() {
  const ShearSpec& sh = spec_.shear;
  const ConsolidationSpec& c = spec_.consolidation;
  const bool cyclic = sh.mode == ShearMode::cyclic;
  const CyclicSpec& cy = sh.cyclic;
  shear_drained_ = sh.mode == ShearMode::drained || (cyclic && !cy.constant_volume);
  // The ring stack replaces the cylinder at the stage's start; a resumed stage has it already.
  if (pos_.phase == 0 && spec_.specimen.lateral == LateralBoundary::rings)
    install_ring_stack(*sim_, spec_);
  set_stage_materials(spec_.contact.friction);
  set_wall_friction(*sim_, sh.cap_friction, sh.lateral_friction);
  sim_->set_time_step(sh.dt_s);
  const double dt = sh.dt_s;
  const double target = c.sigma_zz_Pa;
  ShearState& st = shear_state_;
  {
    // A ball-cap contact's shear spring and dashpot, for the cyclic stress controller (from the
    // materials, so the same when the stage resumes).
    const dem::PairConstants pc =
        sim_->materials().wall_pair(0, spec_.walls.normal_stiffness_N_per_m,
                                    spec_.walls.shear_stiffness_N_per_m, sh.cap_friction);
    wall_shear_to_normal_ = pc.ks / pc.kn;
    wall_shear_dashpot_ = pc.dashpot_s * std::sqrt(std::as_const(*sim_).particles().mass_kg[0]);
  }

  const bool hold_cylinder_volume = !shear_drained_ && sh.cylinder_holds_volume &&
                                    spec_.specimen.lateral == LateralBoundary::cylinder;
  std::vector<double> snapshots;
  for (double g : spec_.output.snapshot_gamma)
    if (g > 0.0 && !cyclic) snapshots.push_back(g);
  std::sort(snapshots.begin(), snapshots.end());
  if (pos_.phase == 0) {
    st = ShearState{};
    const BoundaryReadings b0 = read_boundary(*sim_, cap_area_m2_, radius_m_);
    height_ref_m_ = b0.height_m;
    st.sigma_zz_0_Pa = b0.sigma_zz_Pa;
    st.height_0_m = b0.height_m;
    if (auto* lateral = std::get_if<dem::CylinderWall>(&sim_->walls()[kLateral].shape)) {
      lateral->spin_axis = {0.0, 1.0, 0.0};
      lateral->spin_point_m = {};
    }
    if (!shear_drained_ || cyclic || spec_.specimen.lateral == LateralBoundary::rings) {
      std::string what =
          cyclic
              ? fmt::format(
                    "cyclic, {}-controlled ({} {}), {} {} Hz, up to {} cycles",
                    cy.control == CyclicControl::stress ? "stress" : "strain",
                    cy.control == CyclicControl::stress ? "CSR" : "gamma_a %",
                    cy.control == CyclicControl::stress ? cy.csr : 100.0 * cy.gamma_amplitude,
                    cy.waveform == Waveform::sine ? "sine" : "triangle", cy.frequency_Hz, cy.cycles)
              : std::string(shear_mode_name(sh.mode));
      observer_.on_message(fmt::format(
          "shear: {}, {}; sigma'_zz0 {:.3f} kPa (caps), height {:.4f} mm; lateral boundary {}",
          what,
          shear_drained_ ? "drained (servo on sigma_zz)"
          : (sh.cylinder_holds_volume && spec_.specimen.lateral == LateralBoundary::cylinder)
              ? "constant volume (caps close to h0 cos(theta), holding the tilted cylinder's "
                "volume)"
              : "constant volume (caps fixed in z)",
          st.sigma_zz_0_Pa / kPa, st.height_0_m * 1e3,
          spec_.specimen.lateral == LateralBoundary::rings
              ? fmt::format("{} rings",
                            std::get<dem::RingStackWall>(sim_->walls()[kLateral].shape).count)
              : std::string("tilting cylinder")));
    }
    st.next_sample_gamma = sh.sample_every_gamma;
    record(take_sample(Stage::shear));
    pos_.phase = 1;
    pos_.phase_steps = 0;
  }
  const std::int64_t steps_per_sample =
      std::max<std::int64_t>(1, std::llround(1.0 / (cy.frequency_Hz * cy.samples_per_cycle * dt)));

  for (;;) {
    const BoundaryReadings b = read_boundary(*sim_, cap_area_m2_, radius_m_);
    if (shear_done(b)) break;
    // Vertical: drained, the servo holds each cap on its own stress, at most the shear stage's
    // servo speed, with an integral term that carries the steady speed of a contracting or
    // dilating specimen; constant volume, the caps stay where consolidation left them.
    double v_top = 0.0, v_bot = 0.0;
    if (shear_drained_) {
      const auto& walls = sim_->walls();
      v_top = servo_speed(walls[kTopCap].load, b.sigma_top_Pa, target, cap_area_m2_, dt,
                          c.servo_alpha, sh.servo_max_speed_m_s, wall_dashpot_,
                          sh.servo_integral_time_s, st.servo_top);
      v_bot = servo_speed(walls[kBottomCap].load, b.sigma_bottom_Pa, target, cap_area_m2_, dt,
                          c.servo_alpha, sh.servo_max_speed_m_s, wall_dashpot_,
                          sh.servo_integral_time_s, st.servo_bottom);
    }
    // Caps follow the lateral boundary in x: x_cap = tan(theta) z_cap, reached exactly after this
    // step.
    const double tilt_rate = shear_tilt_rate(b);
    const double tan_next = std::tan(b.tilt_rad + tilt_rate * dt);
    if (hold_cylinder_volume) {
      // Both caps close by half the height change that keeps pi R^2 h / cos(theta) at its start.
      const double close =
          0.5 * (st.height_0_m * std::cos(b.tilt_rad + tilt_rate * dt) - b.height_m) / dt;
      v_top = close;
      v_bot = close;
    }
    dem::PlaneWall& top = plane(*sim_, kTopCap);
    dem::PlaneWall& bottom = plane(*sim_, kBottomCap);
    const double z_top_next = top.point_m.z + v_top * dt;
    const double z_bot_next = bottom.point_m.z - v_bot * dt;
    top.velocity_m_s = {(tan_next * z_top_next - top.point_m.x) / dt, 0.0, v_top};
    bottom.velocity_m_s = {(tan_next * z_bot_next - bottom.point_m.x) / dt, 0.0, -v_bot};
    drive_lateral(*sim_, tilt_rate, tan_next, dt, -v_bot, v_top);
    sim_->step();
    ++pos_.phase_steps;
    ++st.steps;
    st.elapsed_s = static_cast<double>(st.steps) * dt;

    const double gamma = tan_next;
    if (cyclic) {
      st.cycles = cy.frequency_Hz * st.elapsed_s;
      if (st.steps % steps_per_sample == 0) shear_sample(gamma);
    } else if (gamma >= st.next_sample_gamma || gamma >= sh.gamma_max) {
      st.next_sample_gamma += sh.sample_every_gamma;
      shear_sample(gamma);
    }
    while (st.next_snapshot < static_cast<std::int64_t>(snapshots.size()) &&
           gamma >= snapshots[st.next_snapshot]) {
      observer_.on_snapshot(*sim_, snapshots[st.next_snapshot]);
      ++st.next_snapshot;
    }
    if (st.steps % kProgressEvery == 0) {
      if (cyclic) {
        progress(Stage::shear, st.cycles / static_cast<double>(cy.cycles),
                 fmt::format("cycle {:.2f}, gamma {:.3f} %, r_u {:.3f}", st.cycles, 100.0 * gamma,
                             samples_.empty() ? 0.0 : samples_.back().r_u));
      } else {
        progress(Stage::shear, gamma / sh.gamma_max,
                 fmt::format("gamma {:.2f} %, tau/sigma {:.3f}", 100.0 * gamma,
                             b.sigma_zz_Pa > 0 ? b.tau_xz_Pa / b.sigma_zz_Pa : 0.0));
      }
    }
    safe_point();
  }
  stop_lateral(*sim_);
  plane(*sim_, kTopCap).velocity_m_s = {};
  plane(*sim_, kBottomCap).velocity_m_s = {};
  const BoundaryReadings end = read_boundary(*sim_, cap_area_m2_, radius_m_);
  if (cyclic) {
    observer_.on_message(fmt::format(
        "shear: {:.3f} cycles in {} steps; {}; largest |gamma| {:.3f} %, largest r_u {:.3f}{}{}",
        st.cycles, st.steps,
        st.liquefied ? fmt::format("liquefied at cycle {:.2f}", st.cycles_at_liquefaction)
                     : std::string("no liquefaction by the case's criterion"),
        100.0 * st.gamma_sa_max, st.r_u_max,
        cy.control == CyclicControl::stress
            ? fmt::format("; controller: largest |tau - target| at a sample {:.3f} kPa",
                          st.tau_error_max_Pa / kPa)
            : std::string(),
        st.stopped_at_gamma_limit
            ? fmt::format("; stopped: |gamma| reached gamma_max_pct {}", 100.0 * sh.gamma_max)
            : std::string()));
  } else if (shear_drained_) {
    observer_.on_message(fmt::format(
        "shear: reached gamma {:.3f} % in {} steps; servo: largest |sigma_zz - target| at a sample "
        "{:.3f} kPa, {} samples outside the {:.2f} kPa tolerance",
        100.0 * std::tan(end.tilt_rad), st.steps, servo_max_error_Pa_ / kPa, servo_outside_,
        sh.sigma_tolerance_Pa / kPa));
  } else {
    observer_.on_message(fmt::format("shear: reached gamma {:.3f} % in {} steps",
                                     100.0 * std::tan(end.tilt_rad), st.steps));
  }
  if (cyclic && shear_drained_) {
    observer_.on_message(fmt::format(
        "shear: servo: largest |sigma_zz - target| at a sample {:.3f} kPa, {} samples outside the "
        "{:.2f} kPa tolerance",
        servo_max_error_Pa_ / kPa, servo_outside_, sh.sigma_tolerance_Pa / kPa));
  } else if (!shear_drained_) {
    observer_.on_message(fmt::format(
        "shear: constant volume: largest |h - h0| at a sample {:.3g} mm; sigma'_zz {:.3f} kPa at "
        "the end, "
        "r_u {:.4f}",
        st.height_change_max_m * 1e3, end.sigma_zz_Pa / kPa,
        st.sigma_zz_0_Pa > 0.0 ? (st.sigma_zz_0_Pa - end.sigma_zz_Pa) / st.sigma_zz_0_Pa : 0.0));
  }
  next_stage(Stage::shear);
}

void DssRun::check_servo(const Sample& s, double target_Pa) {
  // The servo has lost the specimen when the caps stay off their target by more than half of it
  // for kServoLostSamples rows in a row (1 % of strain at the default sampling): the caps cannot
  // follow the specimen's volume change at the shear rate, or the specimen has failed.
  constexpr std::int64_t kServoLostSamples = 40;
  if (std::abs(s.sigma_zz_Pa - target_Pa) <= 0.5 * target_Pa) {
    pos_.servo_lost_samples = 0;
    return;
  }
  if (++pos_.servo_lost_samples < kServoLostSamples) return;
  throw SimulationFailure(fmt::format(
      "shear stage, step {}: the servo could not hold sigma_zz: {:.3g} kPa against the target "
      "{:.3g} kPa for the last {} samples (gamma {:.3f} %); try a lower [shear] rate_per_s or a "
      "larger [shear] servo_max_speed_mm_per_s",
      s.step, s.sigma_zz_Pa / kPa, target_Pa / kPa, kServoLostSamples, 100.0 * s.gamma));
}

bool DssRun::shear_done(const BoundaryReadings& b) {
  const ShearSpec& sh = spec_.shear;
  if (sh.mode != ShearMode::cyclic) return b.tilt_rad >= std::atan(sh.gamma_max);
  const CyclicSpec& cy = sh.cyclic;
  ShearState& st = shear_state_;
  if (cy.frequency_Hz * static_cast<double>(st.steps) * sh.dt_s >= static_cast<double>(cy.cycles))
    return true;
  if (st.liquefied && cy.stop_at_liquefaction) return true;
  if (std::abs(std::tan(b.tilt_rad)) >= sh.gamma_max) {
    st.stopped_at_gamma_limit = true;
    return true;
  }
  return false;
}

double DssRun::shear_tilt_rate(const BoundaryReadings& b) {
  const ShearSpec& sh = spec_.shear;
  if (sh.mode != ShearMode::cyclic) return sh.rate_per_s;
  const CyclicSpec& cy = sh.cyclic;
  ShearState& st = shear_state_;
  const double dt = sh.dt_s;
  const double gamma = std::tan(b.tilt_rad);
  double gamma_next = 0.0;
  if (cy.control == CyclicControl::strain) {
    gamma_next = strain_target(cy, static_cast<double>(st.steps + 1) * dt);
    st.gamma_rate_per_s = (gamma_next - gamma) / dt;
  } else {
    const auto& walls = sim_->walls();
    const dem::WallLoad& lt = walls[kTopCap].load;
    const dem::WallLoad& lb = walls[kBottomCap].load;
    st.tau_target_Pa = stress_target(cy, st.sigma_zz_0_Pa, static_cast<double>(st.steps) * dt);
    st.gamma_rate_per_s = stress_control_rate(
        b.tau_xz_Pa, st.tau_target_Pa, cap_area_m2_, b.height_m, dt,
        0.5 * (lt.stiffness_sum_N_per_m + lb.stiffness_sum_N_per_m) * wall_shear_to_normal_,
        (lt.contacts + lb.contacts) / 2, wall_shear_dashpot_, cy.controller_alpha,
        cy.max_rate_per_s);
    gamma_next = gamma + st.gamma_rate_per_s * dt;
  }
  return (std::atan(gamma_next) - b.tilt_rad) / dt;
}

void DssRun::shear_sample(double gamma) {
  const ShearSpec& sh = spec_.shear;
  ShearState& st = shear_state_;
  check_health(Stage::shear);
  const Sample s = take_sample(Stage::shear);
  if (shear_drained_) {
    const double error = std::abs(s.sigma_zz_Pa - spec_.consolidation.sigma_zz_Pa);
    servo_max_error_Pa_ = std::max(servo_max_error_Pa_, error);
    if (error > sh.sigma_tolerance_Pa) ++servo_outside_;
  }
  st.height_change_max_m = std::max(st.height_change_max_m, std::abs(s.height_m - st.height_0_m));
  if (sh.mode == ShearMode::cyclic) {
    note_cyclic_sample(sh.cyclic, gamma, s.r_u, st.cycles, st);
    if (sh.cyclic.control == CyclicControl::stress) {
      st.tau_error_max_Pa = std::max(st.tau_error_max_Pa, std::abs(s.tau_xz_Pa - s.tau_target_Pa));
    }
  }
  record(s);
  if (shear_drained_) check_servo(s, spec_.consolidation.sigma_zz_Pa);
}

}  // namespace dss
