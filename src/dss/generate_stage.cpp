#include "dss/generate_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "dss/apparatus.hpp"
#include "dss/dss_run.hpp"
#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/health_check.hpp"
#include "dss/pluviate_stage.hpp"
#include "dss/specimen.hpp"
#include "dss/stage_support.hpp"

namespace dss {

namespace {

double mean_speed(const dem::Particles& p) {
  double s = 0.0;
  for (const dem::Vec3& v : p.velocity_m_s) s += dem::norm(v);
  return p.size() ? s / static_cast<double>(p.size()) : 0.0;
}

// Growth pushes the balls apart at about the growth speed of the radius, and in a loose specimen
// (no gravity) such a gas only cools through rare collisions. Settling therefore calms the
// specimen as PFC's CALM does: every kCalmEvery steps the velocities and spins are zeroed, until
// the mean speed reached in kCalmEvery steps is below the case's threshold.
constexpr std::int64_t kCalmEvery = 100;

}  // namespace

void GenerateStage::run() {
  if (run_.spec_.generation.method == GenerationMethod::pluviation) {
    PluviateStage(run_).run();
    return;
  }
  if (run_.pos_.phase == 0) place();
  if (run_.pos_.phase == 1) grow();
  if (run_.pos_.phase == 2) settle();
  finish();
}

std::int64_t GenerateStage::total_steps() const {
  const GenerationSpec& g = run_.spec_.generation;
  return g.growth_steps + g.settle_max_steps;
}

void GenerateStage::sample_if_due(std::int64_t steps) {
  if (steps % run_.spec_.generation.sample_every_steps != 0) return;
  check_health(*run_.sim_, Stage::generate);
  run_.record(run_.take_sample(Stage::generate));
}

void GenerateStage::place() {
  const CaseSpec& spec = run_.spec_;
  const bool given = !spec.specimen.balls.empty();
  const bool graded = spec.specimen.graded();
  dem::Particles balls = given ? given_balls(spec) : place_balls(spec);
  // Placed balls grow by one factor from r0, the largest's placement radius, to r_final, its
  // final radius (a single size: every ball's); given balls each to the final radius.
  const double r0 = given                    ? start_radius_m(spec)
                    : balls.radius_m.empty() ? 0.5 * spec.specimen.ball_diameter_m
                                             : balls.radius_m[0];
  const double r_final = growth_target_radius_m(spec, r0);
  if (graded) {
    // Each ball's final volume: a placed one's radius times the growth factor, a given one's own.
    const double factor = given ? 1.0 : r_final / r0;
    double v = 0.0;
    for (double r : balls.radius_m) v += 4.0 / 3.0 * std::numbers::pi * std::pow(r * factor, 3);
    run_.solid_volume_m3_ = v;
  } else {
    run_.solid_volume_m3_ = static_cast<double>(balls.size()) * 4.0 / 3.0 * std::numbers::pi *
                            r_final * r_final * r_final;
  }
  dem::SimulationSettings settings;
  settings.dt_s = spec.generation.dt_s;
  settings.skin_m = neighbour_skin_m(spec.specimen);
  const CaseSpec generation_spec = generation_stage_spec(spec);
  run_.sim_ = std::make_unique<dem::Simulation>(
      std::move(balls), ball_materials(generation_spec, spec.generation.friction, 0.0),
      make_apparatus(spec), settings);
  const dem::CriticalTimeStep crit = critical_time_step(generation_spec, start_radius_m(spec));
  const std::size_t n = std::as_const(*run_.sim_).particles().size();
  const std::string time_step =
      fmt::format("dt {:.3g} s = {:.3f} x critical {:.3g} s ({})", settings.dt_s,
                  settings.dt_s / crit.dt_s, crit.dt_s, crit.mode);
  const std::string sizes = graded ? grading_note(spec.specimen) : "";
  RunPosition& pos = run_.pos_;
  const bool skip = given && given_at_final_radius(spec.specimen);
  if (given && graded) {
    double r_max = 0.0;
    for (const GivenBall& b : spec.specimen.balls) r_max = std::max(r_max, b.radius_m);
    run_.observer_.on_message(fmt::format(
        "generate: {} balls from {} (radius {:.4f} to {:.4f} mm, the final radii with a "
        "grading; {}), fill fraction {:.4f}; {}; no growth and no settling (the balls start at "
        "rest): consolidation starts from the file's positions",
        n, spec.specimen.balls_file, r0 * 1e3, r_max * 1e3, sizes, fill_fraction(spec.specimen),
        time_step));
  } else if (given) {
    double r_max = 0.0;
    for (const GivenBall& b : spec.specimen.balls) r_max = std::max(r_max, b.radius_m);
    run_.observer_.on_message(fmt::format(
        "generate: {} balls from {} (radius {:.4f} to {:.4f} mm; final radius {:.4f} mm), fill "
        "fraction at the final radius {:.4f}; {}{}",
        n, spec.specimen.balls_file, r0 * 1e3, r_max * 1e3, r_final * 1e3,
        fill_fraction(spec.specimen), time_step,
        skip ? "; growth skipped (the radii are already the final one) and settling too (the "
               "balls start at rest): consolidation starts from the file's positions"
             : ""));
  } else if (graded) {
    run_.observer_.on_message(fmt::format(
        "generate: {} balls placed at their final radii / {:.4f} (the largest at {:.4f} mm; {}), "
        "fill fraction at the final radii {:.4f}; {}",
        n, r_final / r0, r0 * 1e3, sizes, run_.solid_volume_m3_ / specimen_volume_m3(spec.specimen),
        time_step));
  } else {
    run_.observer_.on_message(fmt::format(
        "generate: {} balls placed at radius {:.4f} mm (multiplier {:.4f}), fill fraction at the "
        "final radius {:.4f}; {}",
        n, r0 * 1e3, r_final / r0, fill_fraction(spec.specimen), time_step));
  }
  run_.record(run_.take_sample(Stage::generate));
  pos.phase = skip ? 3 : 1;
  pos.phase_steps = 0;
  pos.placement_radius_m = pos.radius_now_m = r0;
}

void GenerateStage::grow() {
  const GenerationSpec& g = run_.spec_.generation;
  RunPosition& pos = run_.pos_;
  dem::Simulation& sim = *run_.sim_;
  const double r0 = pos.placement_radius_m;
  const double r_final = growth_target_radius_m(run_.spec_, r0);
  const bool given = !run_.spec_.specimen.balls.empty();
  while (pos.phase_steps < g.growth_steps) {
    const std::int64_t s = ++pos.phase_steps;
    // Linear growth of the radius from r0 to r_final: placed balls all at once (graded ones by the
    // factor that takes the largest from r0 to r_final, every ball by the same); given balls each
    // from its own radius (the smallest is r0), which the fraction 1 / (steps left) of each one's
    // way to r_final gives from its radius alone.
    const double r_next =
        r0 + (r_final - r0) * static_cast<double>(s) / static_cast<double>(g.growth_steps);
    if (given) {
      sim.grow_radii_towards(r_final, 1.0 / static_cast<double>(g.growth_steps - s + 1));
    } else {
      sim.scale_radii(r_next / pos.radius_now_m);
    }
    pos.radius_now_m = r_next;
    sim.step();
    sample_if_due(s);
    if (s % kProgressEvery == 0) {
      run_.progress(Stage::generate, static_cast<double>(s) / total_steps(),
                    fmt::format("radius {:.4f} mm", r_next * 1e3));
    }
    run_.safe_point();
  }
  pos.phase = 2;
  pos.phase_steps = 0;
  pos.mean_speed_m_s = mean_speed(std::as_const(sim).particles());
}

void GenerateStage::settle() {
  const GenerationSpec& g = run_.spec_.generation;
  RunPosition& pos = run_.pos_;
  dem::Simulation& sim = *run_.sim_;
  while (pos.phase_steps < g.settle_max_steps) {
    const std::int64_t settled = pos.phase_steps;
    if (settled % kCalmEvery == 0) {
      if (settled > 0) {
        pos.mean_speed_m_s = mean_speed(std::as_const(sim).particles());
        if (pos.mean_speed_m_s < g.settle_speed_m_s) break;
      }
      dem::Particles& p = sim.particles();
      std::fill(p.velocity_m_s.begin(), p.velocity_m_s.end(), dem::Vec3{});
      std::fill(p.spin_rad_s.begin(), p.spin_rad_s.end(), dem::Vec3{});
    }
    sim.step();
    ++pos.phase_steps;
    sample_if_due(settled + 1);
    if ((settled + 1) % kProgressEvery == 0) {
      run_.progress(Stage::generate, static_cast<double>(g.growth_steps + settled) / total_steps(),
                    fmt::format("settling, mean speed {:.3g} mm/s", pos.mean_speed_m_s * 1e3));
    }
    run_.safe_point();
  }
}

void GenerateStage::finish() {
  const GenerationSpec& g = run_.spec_.generation;
  const double speed = run_.pos_.mean_speed_m_s;
  check_health(*run_.sim_, Stage::generate);
  if (run_.pos_.phase == 3) {
    // A given specimen at its final radii: no step made, the placement's row is the stage's.
    run_.observer_.on_message(
        "generate: no growth and no settling (a given specimen at its "
        "final radii, at rest)");
  } else {
    run_.record(run_.take_sample(Stage::generate));
    run_.observer_.on_message(fmt::format(
        "generate: grown in {} steps{}, settled in {} steps to a mean speed {:.3g} mm/s{}",
        g.growth_steps, run_.spec_.specimen.balls.empty() ? "" : " from the file's radii",
        run_.pos_.phase_steps, speed * 1e3,
        speed > g.settle_speed_m_s ? " (settle_max_steps reached before settle_speed_mm_per_s)"
                                   : ""));
  }
  // Radius expansion grows and settles without gravity; a case may ask for it from here on.
  if (g.gravity) run_.sim_->set_gravity({0.0, 0.0, -kGravity_m_s2});
  run_.next_stage(Stage::consolidate);
}

}  // namespace dss
