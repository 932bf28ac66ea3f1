#include "dss/pluviate_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "dem/contacts.hpp"
#include "dss/apparatus.hpp"
#include "dss/dss_run.hpp"
#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/health_check.hpp"
#include "dss/stage_support.hpp"

namespace dss {

namespace {

// The mean speed of the balls whose centres lie at or below z_m: those the levelling keeps (the
// heap's top, which it removes, rattles on longest).
double mean_speed_below(const dem::Particles& p, double z_m) {
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.position_m[i].z > z_m) continue;
    s += dem::norm(p.velocity_m_s[i]);
    ++n;
  }
  return n ? s / static_cast<double>(n) : 0.0;
}

// Once the last batch has landed, settling calms the specimen as radius expansion does (PFC's
// CALM): every kCalmEvery steps the velocities and spins are zeroed, until the mean speed reached
// in kCalmEvery steps from rest by the balls below the specimen height is below the case's
// threshold. Without it, the tangential springs
// and spins of a bed with no shear dashpot ring on for tens of milliseconds. Every spin is zeroed
// (a spinning ball that lands is thrown up again), but only the velocities of balls that touch
// something: a ball in the air after a bounce falls on under gravity (zeroed, it would hang there,
// 10 nm lower at each calming).
constexpr std::int64_t kCalmEvery = 100;

void calm_touching(dem::Simulation& sim) {
  const dem::Simulation& seen = sim;
  std::vector<char> touching(seen.particles().size(), 0);
  dem::for_each_ball_contact(
      seen, [&](const dem::BallContactView& c) { touching[c.i] = touching[c.j] = 1; });
  dem::for_each_wall_contact(seen, [&](const dem::WallContactView& c) { touching[c.ball] = 1; });
  dem::Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.spin_rad_s[i] = dem::Vec3{};
    if (touching[i]) p.velocity_m_s[i] = dem::Vec3{};
  }
}

double solid_volume_m3(const dem::Particles& p) {
  // Summed in tag order, so that the sum does not depend on the balls' order in memory.
  std::vector<double> v(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    v[p.tag[i]] = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius_m[i], 3);
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum;
}

// Adds batch `batch` of the rain to the engine's balls.
void insert_batch(dem::Simulation& sim, const CaseSpec& spec, const RainPlan& plan,
                  const std::vector<double>& diameters_m, const std::vector<std::int64_t>& starts,
                  std::int64_t batch) {
  const dem::Particles added =
      rain_batch(std::as_const(sim).particles(), spec, plan, diameters_m, starts, batch);
  if (added.size() == 0) return;
  dem::Particles& p = sim.particles();
  for (std::size_t k = 0; k < added.size(); ++k) {
    p.add(added.id[k], added.position_m[k], added.radius_m[k], spec.specimen.density_kg_m3(), 0,
          added.velocity_m_s[k]);
  }
  sim.neighbors().invalidate();
}

// Removes the balls whose centres lie above z_m (the levelling; tags renumbered 0..N-1 in the
// old tag order, ids kept); returns how many were removed.
std::int64_t remove_balls_above(dem::Simulation& sim, double z_m) {
  dem::Particles& p = sim.particles();
  std::vector<std::uint32_t> by_tag(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_tag[p.tag[i]] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> kept;
  for (std::uint32_t i : by_tag) {
    if (p.position_m[i].z <= z_m) kept.push_back(i);
  }
  const auto removed = static_cast<std::int64_t>(p.size() - kept.size());
  p.permute(kept);
  for (std::size_t k = 0; k < p.size(); ++k) p.tag[k] = static_cast<std::uint32_t>(k);
  sim.neighbors().invalidate();
  return removed;
}

}  // namespace

std::int64_t PluviateStage::landing_steps() const {
  // The last batch's slowest ball, from the zone's top down to the bottom cap, in free fall; then
  // a batch interval more for the impacts to die out.
  const double v0 = fall_speed_m_s(run_.spec_, plan_, plan_.zone_top_m);
  const double fall = plan_.zone_top_m + 0.5 * run_.spec_.specimen.height_m;
  const double t = (std::sqrt(v0 * v0 + 2.0 * kGravity_m_s2 * fall) - v0) / kGravity_m_s2;
  return static_cast<std::int64_t>(std::ceil(t / run_.spec_.generation.dt_s)) +
         plan_.steps_per_batch;
}

PluviateStage::PluviateStage(DssRun& run) : run_(run), plan_(rain_plan(run.spec_)) {
  diameters_m_ = rain_diameters(run_.spec_, plan_);
  starts_ = batch_starts(run_.spec_, plan_, diameters_m_);
}

void PluviateStage::run() {
  if (run_.pos_.phase == 0) start();
  if (run_.pos_.phase == kRainingPhase) rain();
  if (run_.pos_.phase == kRainSettlingPhase) settle();
  finish();
}

void PluviateStage::sample_if_due(std::int64_t steps) {
  if (steps % run_.spec_.generation.sample_every_steps != 0) return;
  check_health(*run_.sim_, Stage::generate);
  run_.record(run_.take_sample(Stage::generate));
}

void PluviateStage::start() {
  const CaseSpec& spec = run_.spec_;
  double rained = 0.0;
  for (double d : diameters_m_) rained += std::numbers::pi / 6.0 * d * d * d;
  run_.solid_volume_m3_ = rained;  // until the levelling
  dem::SimulationSettings settings;
  settings.dt_s = spec.generation.dt_s;
  settings.skin_m = neighbour_skin_m(spec.specimen);
  settings.gravity_m_s2 = {0.0, 0.0, -kGravity_m_s2};
  std::vector<dem::Wall> walls = make_apparatus(spec);
  // The top cap as a lid above the insertion zone; the lateral cylinder is unbounded in z, so the
  // mould reaches above the zone.
  std::get<dem::PlaneWall>(walls[kTopCap].shape).point_m.z = plan_.lid_m;
  // The grains as they are: the case's contact law, friction and rolling friction.
  run_.sim_ = std::make_unique<dem::Simulation>(
      rain_batch(dem::Particles{}, spec, plan_, diameters_m_, starts_, 0),
      ball_materials(spec, spec.contact.friction, spec.contact.rolling_friction), std::move(walls),
      settings);
  const ConsolidationSpec& c = spec.consolidation;
  set_wall_friction(*run_.sim_, c.wall_friction, c.wall_friction, spec.walls.rolling_friction);
  const dem::CriticalTimeStep crit =
      critical_time_step(pluviation_stage_spec(spec), final_smallest_radius_m(spec.specimen));
  run_.observer_.on_message(fmt::format(
      "generate: pluviation of {} balls{} in {} batches, one every {} steps ({:.3g} ms; {:.4g} "
      "kg/m^2/s over the opening), inserted {:.3f} to {:.3f} mm above the specimen's top at the "
      "speed of a {:g} mm drop ({:.4g} m/s at the top); dt {:.3g} s = {:.3f} x critical {:.3g} s "
      "({})",
      plan_.balls, spec.specimen.graded() ? " (" + grading_note(spec.specimen) + ")" : "",
      batches(), plan_.steps_per_batch, plan_.steps_per_batch * spec.generation.dt_s * 1e3,
      spec.generation.deposition_rate_kg_m2_s, (plan_.zone_bottom_m - plan_.z_specimen_top_m) * 1e3,
      (plan_.zone_top_m - plan_.z_specimen_top_m) * 1e3, spec.generation.drop_height_m * 1e3,
      plan_.drop_speed_m_s, spec.generation.dt_s, spec.generation.dt_s / crit.dt_s, crit.dt_s,
      crit.mode));
  run_.record(run_.take_sample(Stage::generate));
  run_.pos_.phase = kRainingPhase;
  run_.pos_.phase_steps = 0;
}

void PluviateStage::rain() {
  RunPosition& pos = run_.pos_;
  dem::Simulation& sim = *run_.sim_;
  const std::int64_t total = rain_steps() + run_.spec_.generation.settle_max_steps;
  while (pos.phase_steps < rain_steps()) {
    const std::int64_t s = pos.phase_steps;
    // Batch 0 came with the engine; the others just before the step that starts their interval.
    if (s % plan_.steps_per_batch == 0 && s > 0) {
      insert_batch(sim, run_.spec_, plan_, diameters_m_, starts_, s / plan_.steps_per_batch);
    }
    sim.step();
    ++pos.phase_steps;
    sample_if_due(s + 1);
    if ((s + 1) % kProgressEvery == 0) {
      run_.progress(Stage::generate, static_cast<double>(s + 1) / total,
                    fmt::format("raining, {} of {} balls", std::as_const(sim).particles().size(),
                                plan_.balls));
    }
    run_.safe_point();
  }
  pos.phase = kRainSettlingPhase;
  pos.phase_steps = 0;
  pos.mean_speed_m_s = mean_speed_below(std::as_const(sim).particles(), plan_.z_specimen_top_m);
}

void PluviateStage::settle() {
  const GenerationSpec& g = run_.spec_.generation;
  RunPosition& pos = run_.pos_;
  dem::Simulation& sim = *run_.sim_;
  const std::int64_t total = rain_steps() + g.settle_max_steps;
  const std::int64_t landed = landing_steps();
  while (pos.phase_steps < g.settle_max_steps) {
    const std::int64_t settled = pos.phase_steps;
    if (settled >= landed && (settled - landed) % kCalmEvery == 0) {
      if (settled > landed) {
        pos.mean_speed_m_s =
            mean_speed_below(std::as_const(sim).particles(), plan_.z_specimen_top_m);
        if (pos.mean_speed_m_s < g.settle_speed_m_s) break;
      }
      calm_touching(sim);
    }
    sim.step();
    ++pos.phase_steps;
    sample_if_due(rain_steps() + settled + 1);
    if ((settled + 1) % kProgressEvery == 0) {
      run_.progress(Stage::generate, static_cast<double>(rain_steps() + settled + 1) / total,
                    fmt::format("settling, mean speed {:.3g} mm/s", pos.mean_speed_m_s * 1e3));
    }
    run_.safe_point();
  }
}

void PluviateStage::finish() {
  const CaseSpec& spec = run_.spec_;
  dem::Simulation& sim = *run_.sim_;
  check_health(sim, Stage::generate);
  const std::size_t rained = std::as_const(sim).particles().size();
  // The lab's vacuum: every ball whose centre lies above the specimen's height goes.
  const std::int64_t removed = remove_balls_above(sim, plan_.z_specimen_top_m);
  const dem::Particles& p = std::as_const(sim).particles();
  double top = -0.5 * spec.specimen.height_m;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position_m[i].z + p.radius_m[i]);
  cap_plane(sim, kTopCap).point_m.z = top;
  // The list afresh for the balls kept and the cap's new place (its candidates were found at the
  // lid): the sample below and the checkpoint at the stage's end read it.
  dem::NeighborList& list = sim.neighbors();
  list.rebuild(sim.particles(), sim.walls());
  const double z_bottom = cap_plane(sim, kBottomCap).point_m.z;
  run_.initial_height_m_ = run_.height_ref_m_ = top - z_bottom;
  run_.solid_volume_m3_ = solid_volume_m3(std::as_const(sim).particles());
  sim.set_gravity(spec.generation.gravity ? dem::Vec3{0.0, 0.0, -kGravity_m_s2} : dem::Vec3{});
  run_.record(run_.take_sample(Stage::generate));
  const double speed = run_.pos_.mean_speed_m_s;
  run_.observer_.on_message(fmt::format(
      "generate: {} balls rained, settled in {} steps to a mean speed {:.3g} mm/s{}; {} above the "
      "specimen's height removed, {} kept, the top cap placed on the highest at {:.4f} mm (fill "
      "fraction {:.4f}); gravity {}",
      rained, run_.pos_.phase_steps, speed * 1e3,
      speed > spec.generation.settle_speed_m_s
          ? " (settle_max_steps reached before settle_speed_mm_per_s)"
          : "",
      removed, p.size(), run_.initial_height_m_ * 1e3,
      run_.solid_volume_m3_ / (std::numbers::pi * 0.25 * spec.specimen.diameter_m *
                               spec.specimen.diameter_m * run_.initial_height_m_),
      spec.generation.gravity ? "stays on ([generation] gravity = true)" : "off from here on"));
  run_.next_stage(Stage::consolidate);
}

}  // namespace dss
