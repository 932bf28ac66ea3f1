#include "cli/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "cli/verbs.hpp"
#include "dss/dss_run.hpp"
#include "dss/feasibility.hpp"
#include "dssdem_version.hpp"
#include "io/input_error.hpp"
#include "io/vtk_writer.hpp"
#include "report/report.hpp"
#include "results/case_config.hpp"
#include "results/checkpoint.hpp"
#include "results/force_chains.hpp"
#include "results/run_outputs.hpp"

namespace cli {

dss::CaseSpec load_case(const RunOptions& o) {
  dss::CaseSpec spec = results::read_case(o.case_file);
  if (o.scale) {
    if (!(*o.scale > 0.0) || !std::isfinite(*o.scale)) {
      throw io::InputError(fmt::format("--scale: found {}, expected a number > 0", *o.scale));
    }
    dss::apply_scale(spec, *o.scale);
    // The sphere scales with the specimen but the balls do not: below scale 0.5 the paper's
    // sphere would reach the caps, so it is reduced to the largest that fits (and said so).
    const double limit = 0.5 * std::min(spec.specimen.height_m, spec.specimen.diameter_m) -
                         0.5 * spec.specimen.ball_diameter_m;
    if (spec.measurement.sphere_radius_m > limit && limit > 0.0) {
      if (o.notes)
        fmt::print(stderr,
                   "note: --scale {}: measurement sphere radius reduced from {:.3g} mm to {:.3g} "
                   "mm to fit the specimen\n",
                   *o.scale, spec.measurement.sphere_radius_m * 1e3, limit * 1e3);
      spec.measurement.sphere_radius_m = limit;
    }
  }
  if (o.gamma_max_pct) {
    if (!(*o.gamma_max_pct > 0.0 && *o.gamma_max_pct <= 100.0)) {
      throw io::InputError(
          fmt::format("--gamma-max: found {}, expected a strain in (0, 100] %", *o.gamma_max_pct));
    }
    spec.shear.gamma_max = *o.gamma_max_pct / 100.0;
  }
  if (o.scale || o.gamma_max_pct)
    results::check_case_physics(spec, o.case_file + " (with command-line overrides)");
  return spec;
}

namespace {

const char* stage_label(dss::Stage s) {
  return dss::stage_name(s);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A run stopped by SIGINT or SIGTERM after writing its checkpoint.
struct RunInterrupted {
  int signal;
  std::int64_t step;
  std::string checkpoint;
};

results::HistoryWriter open_history(const std::string& dir, const results::ResultsState* resumed) {
  const std::string path = dir + "/history.csv";
  return resumed ? results::HistoryWriter(path, resumed->history_bytes)
                 : results::HistoryWriter(path);
}

// Writes what the run produces into the results folder, shows progress, and writes the
// checkpoints: every checkpoint_every_s of wall time, at each stage's end, and on an interrupt.
// `resumed` is the checkpoint's record of the folder when the run resumes from one.
class FolderObserver : public dss::RunObserver {
 public:
  FolderObserver(const std::string& dir, bool quiet, bool vtk, double checkpoint_every_s,
                 const dss::CaseSpec& spec, const results::ResultsState* resumed = nullptr)
      : dir_(dir),
        history_(open_history(dir, resumed)),
        log_(dir + "/log.txt", resumed != nullptr),
        quiet_(quiet),
        vtk_(vtk),
        series_(dir + "/vtk/snapshots.pvd"),
        start_(std::chrono::steady_clock::now()),
        stage_start_(start_),
        spec_(spec),
        checkpoint_every_s_(checkpoint_every_s),
        last_checkpoint_(start_) {
    if (resumed) {
      series_.load_existing();
      series_.keep_first(resumed->vtk_series_entries);
      wall_before_ = resumed->wall_seconds;
      sessions_ = resumed->sessions + 1;
    }
  }

  void on_sample(const dss::Sample& s) override { history_.write(s); }

  void on_safe_point(const dss::DssRun& run, bool stage_end) override {
    const int signal = interrupt_signal();
    if (!stage_end && signal == 0) {
      // A clock read every 16 steps is enough for an interval of seconds.
      if (checkpoint_every_s_ <= 0.0 || ++safe_points_ % 16 != 0) return;
      if (seconds_since(last_checkpoint_) < checkpoint_every_s_) return;
    }
    const std::string path = save(run);
    if (signal != 0) throw RunInterrupted{signal, run.simulation().step_count(), path};
  }

  // Writes a checkpoint of the run now; returns its path.
  std::string save(const dss::DssRun& run) {
    results::ResultsState r;
    r.history_bytes = history_.bytes();
    r.vtk_series_entries = series_.size();
    r.wall_seconds = wall_seconds();
    r.sessions = sessions_;
    const std::string path = results::write_checkpoint(
        dir_, run.simulation().step_count(),
        results::encode_checkpoint(spec_, run.state(), run.simulation(), r));
    last_checkpoint_ = std::chrono::steady_clock::now();
    log_.line(fmt::format("checkpoint: {} ({} stage, step {})", path,
                          stage_label(run.position().stage), run.simulation().step_count()));
    return path;
  }

  // Wall time of this run, over all its sessions (a killed session's time after its last
  // checkpoint is lost).
  double wall_seconds() const { return wall_before_ + seconds_since(start_); }

  // Force chains (for `report`) and, if asked, VTK snapshots (for ParaView) at a chosen strain.
  void on_snapshot(const dem::Simulation& sim, double gamma) override {
    const std::string label = fmt::format("gamma_{:.2f}pct", 100.0 * gamma);
    std::filesystem::create_directories(dir_ + "/forcechains");
    results::write_force_chains(
        sim, dir_ + "/forcechains/" + results::force_chain_file_name(100.0 * gamma));
    if (vtk_) {
      std::filesystem::create_directories(dir_ + "/vtk");
      io::write_vtk_snapshot(sim, dir_ + "/vtk", label,
                             {{"gamma_pct", 100.0 * gamma}, {"time_s", sim.time_s()}});
      series_.add_snapshot(sim.time_s(), label);
      series_.write();
    }
    on_message(fmt::format("snapshot at gamma {:.2f} %: forcechains/{}{}", 100.0 * gamma,
                           results::force_chain_file_name(100.0 * gamma),
                           vtk_ ? ", vtk/" + label + "_*.vtp" : ""));
  }

  void on_message(const std::string& text) override {
    log_.line(text);
    progress_.finish();
    fmt::print(stderr, "{}\n", text);
  }

  void on_progress(const dss::RunProgress& p) override {
    // A stage's clock starts at its first report, not at the first one shown, so that its rate
    // and ETA count all of it.
    const auto now = std::chrono::steady_clock::now();
    if (p.stage != stage_) {
      stage_ = p.stage;
      stage_start_ = now;
      stage_start_step_ = p.step;
    }
    if (quiet_ || !progress_.due()) return;
    const double stage_elapsed = std::chrono::duration<double>(now - stage_start_).count();
    const double rate = stage_elapsed > 0 ? (p.step - stage_start_step_) / stage_elapsed : 0.0;
    const double eta = p.fraction > 0.01 ? stage_elapsed * (1.0 - p.fraction) / p.fraction : NAN;
    progress_.update(fmt::format("{:<11} {:5.1f} %  {}  {:.0f} steps/s  stage ETA {}",
                                 stage_label(p.stage), 100.0 * p.fraction, p.detail, rate,
                                 format_duration(eta)));
  }

  void finish() { progress_.finish(); }

 private:
  std::string dir_;
  results::HistoryWriter history_;
  results::LogWriter log_;
  bool quiet_;
  bool vtk_;
  io::PvdSeries series_;
  Progress progress_;
  std::chrono::steady_clock::time_point start_, stage_start_;
  dss::Stage stage_ = dss::Stage::generate;
  std::int64_t stage_start_step_ = 0;
  const dss::CaseSpec& spec_;
  double checkpoint_every_s_;
  std::chrono::steady_clock::time_point last_checkpoint_;
  std::uint64_t safe_points_ = 0;
  double wall_before_ = 0.0;
  std::uint32_t sessions_ = 1;
};

// Runs (or goes on with) `run` to its end, an interrupt or a failure; writes summary.json and,
// at the end, the figures. Returns the exit code.
int drive(dss::DssRun& run, FolderObserver& observer, const std::string& dir) {
  results::RunStats stats;
  stats.threads = omp_get_max_threads();
  stats.version = dssdem::kVersion;
  int code = 0;
  std::string stopped;
  {
    InterruptGuard guard;
    try {
      run.run_all();
    } catch (const dss::SimulationFailure& e) {
      stats.status = std::string("failed: ") + e.what();
      stopped = fmt::format(
          "the simulation failed: {}; the history so far is in {}/history.csv and "
          "the last checkpoint (if any) in {}",
          e.what(), dir, results::checkpoint_dir(dir));
      code = 3;
    } catch (const RunInterrupted& e) {
      stats.status =
          fmt::format("interrupted at step {}: continue with `dssdem resume {}`", e.step, dir);
      stopped = fmt::format(
          "interrupted (signal {}) at step {}: checkpoint written to {}; continue "
          "the run with: dssdem resume {}",
          e.signal, e.step, e.checkpoint, dir);
      code = 130;
    }
  }
  observer.finish();
  stats.wall_seconds = observer.wall_seconds();
  if (run.started()) {
    io::write_file_atomically(dir + "/summary.json", summary_json(run, stats).dump(2) + "\n");
  }
  if (code != 0) {
    observer.on_message(stopped);
    return code;
  }
  // The figures of the run (report.html included) in DIR/figures; a missing plotting tool costs
  // the figures, not the results.
  try {
    report::ReportOptions ro;
    ro.run_dirs = {dir};
    report::make_report(ro);
  } catch (const std::exception& e) {
    observer.on_message(std::string("warning: the figures could not be drawn: ") + e.what());
  }
  observer.on_message(fmt::format("done in {}: results in {} (figures in {}/figures)",
                                  format_duration(stats.wall_seconds), dir, dir));
  return 0;
}

}  // namespace

int run_case(const RunOptions& o) {
  const dss::CaseSpec spec = load_case(o);
  const std::string dir = o.out_dir.empty() ? "results/" + spec.id : o.out_dir;
  if (!o.force && std::filesystem::exists(results::checkpoint_dir(dir))) {
    throw io::InputError(fmt::format(
        "{}: the results folder holds a run's checkpoint; continue that run with `dssdem resume "
        "{}`, or pass --force to start again (the checkpoint is then removed)",
        dir, dir));
  }
  io::prepare_output_dir(dir, o.force);
  results::remove_checkpoints(
      dir);  // a forced run starts afresh: no old checkpoint may be resumed into it
  io::write_file_atomically(dir + "/case.toml", results::case_to_toml(spec));

  FolderObserver observer(dir, o.quiet, spec.output.vtk, o.checkpoint_every_s, spec);
  observer.on_message(fmt::format(
      "dssdem {} run {}: case {}, {} balls, scale {}, {} threads; results in {}", dssdem::kVersion,
      o.case_file, spec.id, spec.specimen.n_balls, spec.scale, omp_get_max_threads(), dir));
  dss::DssRun run(spec, observer);
  return drive(run, observer, dir);
}

int resume_run(const ResumeOptions& o) {
  if (!std::filesystem::is_directory(o.dir)) {
    throw io::InputError(fmt::format(
        "{}: no such results folder, expected the --out folder of a `dssdem run`", o.dir));
  }
  std::string path;
  std::vector<std::string> skipped;
  results::Checkpoint c = results::read_newest_checkpoint(o.dir, path, skipped);
  const dss::CaseSpec spec = c.spec;
  FolderObserver observer(o.dir, o.quiet, spec.output.vtk, o.checkpoint_every_s, spec, &c.results);
  for (const std::string& s : skipped) observer.on_message("resume: passed over " + s);
  const dss::RunPosition pos = c.run.position;
  observer.on_message(fmt::format(
      "dssdem {} resume {}: case {} from {} ({} stage{}, step {}), {} threads; history.csv cut "
      "to its {} bytes at the checkpoint",
      dssdem::kVersion, o.dir, spec.id, path, stage_label(pos.stage),
      pos.finished ? ", finished" : "", c.sim->step_count(), omp_get_max_threads(),
      c.results.history_bytes));
  dss::DssRun run(spec, observer, std::move(c.run), std::move(c.sim));
  return drive(run, observer, o.dir);
}

int check_case(const RunOptions& o) {
  // Reads and checks only: it opens nothing for writing.
  const dss::CaseSpec spec = load_case(o);
  const double r = 0.5 * spec.specimen.ball_diameter_m;
  const dem::CriticalTimeStep crit = dss::critical_time_step(spec, r);
  const dem::CriticalTimeStep crit_gen =
      dss::critical_time_step(dss::generation_stage_spec(spec), r / dss::radius_multiplier(spec));
  fmt::print("{}: case {} is valid\n", o.case_file, spec.id);
  fmt::print(
      "  {} balls, fill fraction {:.3f} at the final radius (limit {:.2f}), placement radius "
      "multiplier {:.4f}\n",
      spec.specimen.n_balls, dss::fill_fraction(spec.specimen), dss::kMaxFillFraction,
      dss::radius_multiplier(spec));
  fmt::print(
      "  dt: generation {:.3g} s = {:.3f} x critical, consolidation {:.3g} s = {:.3f} x, "
      "shear {:.3g} s = {:.3f} x (critical {:.3g} s, {})\n",
      spec.generation.dt_s, spec.generation.dt_s / crit_gen.dt_s, spec.consolidation.dt_s,
      spec.consolidation.dt_s / crit.dt_s, spec.shear.dt_s, spec.shear.dt_s / crit.dt_s, crit.dt_s,
      crit.mode);
  return 0;
}

namespace {
void add_case_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("CASE", o.case_file, "Case file (TOML)")->required();
  cmd->add_option("--scale", o.scale,
                  "Multiply the specimen's diameter and height by S (balls by S^3)");
  cmd->add_option("--gamma-max", o.gamma_max_pct, "Final shear strain, % (overrides the case)");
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
      ->check(CLI::NonNegativeNumber);
  add_threads_option(cmd, common);
  return {cmd, [o] { return run_case(*o); }};
}

Verb add_resume_verb(CLI::App& app, CommonOptions& common) {
  auto o = std::make_shared<ResumeOptions>();
  CLI::App* cmd =
      app.add_subcommand("resume", "Continue an interrupted run from its newest valid checkpoint");
  cmd->add_option("DIR", o->dir, "Results folder of the run")->required();
  cmd->add_flag("--quiet", o->quiet, "No live progress line");
  cmd->add_option("--checkpoint-every", o->checkpoint_every_s,
                  "Wall seconds between checkpoints (default 300; 0: at stage ends only)")
      ->check(CLI::NonNegativeNumber);
  add_threads_option(cmd, common);
  return {cmd, [o] { return resume_run(*o); }};
}

Verb add_check_verb(CLI::App& app, CommonOptions&) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd =
      app.add_subcommand("check", "Validate a DSS case without running it (writes nothing)");
  add_case_options(cmd, *o);
  return {cmd, [o] { return check_case(*o); }};
}

}  // namespace cli
