#include "cli/run_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "cli/interrupt.hpp"
#include "cli/option_checks.hpp"
#include "cli/progress.hpp"
#include "cli/run_driver.hpp"
#include "cli/verbs.hpp"
#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/pluviation.hpp"
#include "dss/scale.hpp"
#include "dss/specimen.hpp"
#include "io/input_error.hpp"
#include "results/case_config.hpp"

namespace cli {

dss::CaseSpec load_case(const RunOptions& o) {
  dss::CaseSpec spec = results::read_case(o.case_file, !o.unchecked_time_step);
  apply_overrides(spec, o, o.case_file);
  return spec;
}

void apply_overrides(dss::CaseSpec& spec, const RunOptions& o, const std::string& source) {
  if (o.scale) {
    if (!(*o.scale > 0.0) || !std::isfinite(*o.scale)) {
      throw io::InputError(fmt::format("--scale: found {}, expected a number > 0", *o.scale));
    }
    const dss::ScaleNotes notes = dss::scale_case(spec, *o.scale);
    if (notes.sphere_reduced_from_m && o.notes) {
      fmt::print(stderr,
                 "note: --scale {}: measurement sphere radius reduced from {:.3g} mm to {:.3g} "
                 "mm to fit the specimen\n",
                 *o.scale, *notes.sphere_reduced_from_m * 1e3,
                 spec.measurement.sphere_radius_m * 1e3);
    }
  }
  if (o.gamma_max_pct) {
    if (!(*o.gamma_max_pct > 0.0 && *o.gamma_max_pct <= 100.0)) {
      throw io::InputError(
          fmt::format("--gamma-max: found {}, expected a strain in (0, 100] %", *o.gamma_max_pct));
    }
    spec.shear.gamma_max = *o.gamma_max_pct / 100.0;
  }
  if (o.seed) spec.specimen.seed = *o.seed;
  if (o.scale || o.gamma_max_pct)
    results::check_case_physics(spec, source + " (with command-line overrides)",
                                !o.unchecked_time_step);
}

namespace {

// The command line's side of a run: a live progress line on stderr (none with --quiet), the
// messages on stderr, and a checkpoint and a stop on SIGINT or SIGTERM while the run steps.
class ConsoleControl : public RunControl {
 public:
  explicit ConsoleControl(bool quiet) : quiet_(quiet) {}

  std::string stop_reason() override {
    const int signal = interrupt_signal();
    return signal == 0 ? std::string() : fmt::format("signal {}", signal);
  }
  void message(const std::string& text) override { fmt::print(stderr, "{}\n", text); }
  void progress(const ProgressReport& r) override {
    if (quiet_ || !progress_.due()) return;
    const dss::RunProgress& p = r.progress;
    const std::string rate =
        std::isfinite(r.steps_per_s) ? fmt::format("{:.0f}", r.steps_per_s) : std::string("?");
    progress_.update(fmt::format("{:<11} {:5.1f} %  {}  {} steps/s  stage ETA {}",
                                 dss::stage_name(p.stage), 100.0 * p.fraction, p.detail, rate,
                                 format_duration(r.stage_eta_s)));
  }
  void end_progress() override { progress_.finish(); }
  void stepping(bool on) override {
    if (on) {
      guard_.emplace();
    } else {
      guard_.reset();
    }
  }

 private:
  bool quiet_;
  Progress progress_;
  std::optional<InterruptGuard> guard_;
};

}  // namespace

int run_case(const RunOptions& o) {
  const dss::CaseSpec spec = load_case(o);
  DriveOptions d;
  d.out_dir = o.out_dir.empty() ? "results/" + spec.id : o.out_dir;
  d.force = o.force;
  d.checkpoint_every_s = o.checkpoint_every_s;
  d.stop_after = o.stop_after;
  ConsoleControl control(o.quiet);
  return start_run(spec, o.case_file, d, control);
}

int resume_run(const ResumeOptions& o) {
  DriveOptions d;
  d.out_dir = o.dir;
  d.checkpoint_every_s = o.checkpoint_every_s;
  d.stop_after = o.stop_after;
  ConsoleControl control(o.quiet);
  return resume_run_in(d, control);
}

int check_case(const RunOptions& o) {
  // Reads and checks only: it opens nothing for writing.
  const dss::CaseSpec spec = load_case(o);
  fmt::print("{}: case {} is valid\n", o.case_file, spec.id);
  if (spec.generation.method == dss::GenerationMethod::pluviation) {
    const dss::RainPlan plan = dss::rain_plan(spec);
    fmt::print(
        "  pluviation: {} balls rained (they would fill the height and one more diameter at "
        "{:.2f}), in batches filling {:.3f} of the insertion zone {:.3f} to {:.3f} mm above the "
        "specimen's top, crossing it at {:.4g} m/s; levelled at {:g} mm\n",
        plan.balls, dss::kRainFillFraction, plan.stream_fill,
        (plan.zone_bottom_m - plan.z_specimen_top_m) * 1e3,
        (plan.zone_top_m - plan.z_specimen_top_m) * 1e3, plan.drop_speed_m_s,
        spec.specimen.height_m * 1e3);
  } else if (spec.specimen.balls.empty()) {
    fmt::print(
        "  {} balls, fill fraction {:.3f} at the final radius (limit {:.2f}), placement radius "
        "multiplier {:.4f}\n",
        spec.specimen.n_balls, dss::fill_fraction(spec.specimen), dss::kMaxFillFraction,
        dss::radius_multiplier(spec));
  } else {
    fmt::print(
        "  {} balls from {} (smallest radius {:.4f} mm; {}), fill fraction {:.3f} at the final "
        "radius (limit {:.2f})\n",
        spec.specimen.n_balls, spec.specimen.balls_file, dss::start_radius_m(spec) * 1e3,
        dss::given_at_final_radius(spec.specimen)
            ? "all at the final radius: no growth, no settling"
            : "grown to the final radius",
        dss::fill_fraction(spec.specimen), dss::kMaxFillFraction);
  }
  if (spec.specimen.graded()) {
    const double v = dss::mean_ball_volume_m3(spec.specimen);
    fmt::print(
        "  grading: {}; a ball's mean volume {:.4g} mm3 (by number), so {} balls fill 0.60 of "
        "the specimen\n",
        dss::grading_note(spec.specimen), v * 1e9,
        static_cast<std::int64_t>(0.6 * dss::specimen_volume_m3(spec.specimen) / v));
  }
  for (const dss::StageTimeStep& s : dss::stage_time_steps(spec)) {
    fmt::print(
        "  dt {}: {:.3g} s = {:.3f} x the assembly bound {:.3g} s ({}); refused above {:.3g} s "
        "({}); single-contact bound {:.3g} s\n",
        s.section, s.dt_s, s.dt_s / s.assembly.dt_s, s.assembly.dt_s, s.assembly.mode,
        s.refusal.dt_s, s.refusal.mode, s.single_contact.dt_s);
  }
  if (spec.contact.model == dem::ContactModel::hertz_mindlin) {
    // The smallest ball's (the one that sets the time steps; one size: its radius).
    const double t_r = dss::rayleigh_time_step(spec, dss::final_smallest_radius_m(spec.specimen));
    fmt::print(
        "  hertz_mindlin: the bounds take the contacts' stiffness at an overlap of {:.3g} R* (a "
        "force pi d^2 sigma_zz); Rayleigh time {:.3g} s (shear dt = {:.3f} of it)\n",
        dss::expected_overlap_ratio(spec), t_r, spec.shear.dt_s / t_r);
  }
  for (const std::string& w : results::time_step_warnings(spec)) fmt::print("  warning: {}\n", w);
  return 0;
}

void add_stop_after_option(CLI::App* cmd, std::optional<dss::Stage>& stop_after) {
  cmd->add_option_function<std::string>(
         "--stop-after",
         [&stop_after](const std::string& v) {
           stop_after = v == "generate" ? dss::Stage::generate : dss::Stage::consolidate;
         },
         "End the run after this stage (generate or consolidate); `dssdem resume DIR` goes on")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            if (v == "generate" || v == "consolidate") return {};
            return fmt::format("found \"{}\", expected generate or consolidate", v);
          },
          "generate|consolidate"));
}

namespace {
void add_case_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("CASE", o.case_file, "Case file (TOML)")->required();
  cmd->add_option("--scale", o.scale,
                  "Multiply the specimen's diameter and height by S (balls by S^3)");
  cmd->add_option("--gamma-max", o.gamma_max_pct, "Final shear strain, % (overrides the case)");
  cmd->add_option("--seed", o.seed, "Seed of the specimen's placement (overrides [specimen] seed)")
      ->check(integer_in(0));
  cmd->add_flag("--unchecked-time-step", o.unchecked_time_step,
                "Accept a stage's dt_s above its refusal limit (for measuring the stability "
                "limits, tools/dt_stability.py; such a run may go unstable)");
}
}  // namespace

Verb add_run_verb(CLI::App& app, CommonOptions& common) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a DSS case: generate, consolidate, shear");
  add_case_options(cmd, *o);
  cmd->add_option("--out", o->out_dir, "Results folder (default results/<case id>)");
  cmd->add_flag("--force", o->force, "Write over an existing results folder");
  cmd->add_flag("--quiet", o->quiet, "No live progress line");
  cmd->add_option("--checkpoint-every", o->checkpoint_every_s,
                  "Wall seconds between checkpoints (default 300; 0: at stage ends only)")
      ->check(number_at_least(0.0));
  add_stop_after_option(cmd, o->stop_after);
  add_threads_option(cmd, common);
  return {cmd, [o] { return run_case(*o); },
          "dssdem run cases/paper/K5e5-F0.2-100-D-M.toml --out results/ref"};
}

Verb add_resume_verb(CLI::App& app, CommonOptions& common) {
  auto o = std::make_shared<ResumeOptions>();
  CLI::App* cmd =
      app.add_subcommand("resume", "Continue an interrupted run from its newest valid checkpoint");
  cmd->add_option("DIR", o->dir, "Results folder of the run")->required();
  cmd->add_flag("--quiet", o->quiet, "No live progress line");
  cmd->add_option("--checkpoint-every", o->checkpoint_every_s,
                  "Wall seconds between checkpoints (default 300; 0: at stage ends only)")
      ->check(number_at_least(0.0));
  add_stop_after_option(cmd, o->stop_after);
  add_threads_option(cmd, common);
  return {cmd, [o] { return resume_run(*o); }, "dssdem resume results/ref"};
}

Verb add_check_verb(CLI::App& app, CommonOptions&) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd =
      app.add_subcommand("check", "Validate a DSS case without running it (writes nothing)");
  add_case_options(cmd, *o);
  return {cmd, [o] { return check_case(*o); }, "dssdem check cases/paper/K5e5-F0.2-100-D-M.toml"};
}

}  // namespace cli
