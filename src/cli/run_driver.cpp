#include "cli/run_driver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "cli/progress.hpp"
#include "dssdem_version.hpp"
#include "io/input_error.hpp"
#include "report/report.hpp"
#include "results/case_config.hpp"
#include "results/checkpoint.hpp"
#include "results/run_recorder.hpp"

namespace cli {

namespace {

const char* stage_label(dss::Stage s) {
  return dss::stage_name(s);
}

// A run stopped by its control after writing its checkpoint.
struct RunStopped {
  std::string reason;
  std::int64_t step;
  std::string checkpoint;
};

// The run's recorder (results/run_recorder.hpp) with its control's side: messages, progress and
// a checkpoint and a stop when the control asks for one.
class ControlledRecorder : public results::RunRecorder {
 public:
  ControlledRecorder(const std::string& dir, double checkpoint_every_s, const dss::CaseSpec& spec,
                     RunControl& control, const results::ResultsState* resumed = nullptr)
      : results::RunRecorder(dir, spec.output.vtk, checkpoint_every_s, spec, resumed),
        control_(control),
        stage_start_(std::chrono::steady_clock::now()) {}

  void on_safe_point(const dss::DssRun& run, bool stage_end) override {
    std::string reason = control_.stop_reason();
    if (reason.empty()) return results::RunRecorder::on_safe_point(run, stage_end);
    const std::string path = save_checkpoint(run);
    throw RunStopped{std::move(reason), run.simulation().step_count(), path};
  }

  void on_sample(const dss::Sample& s) override {
    results::RunRecorder::on_sample(s);
    control_.sample(s);
  }

  void on_message(const std::string& text) override {
    results::RunRecorder::on_message(text);
    control_.end_progress();
    control_.message(text);
  }

  void on_progress(const dss::RunProgress& p) override {
    // A stage's clock starts at its first report, so that its rate and ETA count all of it.
    const auto now = std::chrono::steady_clock::now();
    // A stage that starts part done (a resumed run, or a stage whose first report comes late)
    // has its ETA from the fraction done since that report; before any step of it, no rate.
    if (p.stage != stage_) {
      stage_ = p.stage;
      stage_start_ = now;
      stage_start_step_ = p.step;
      stage_start_fraction_ = p.fraction;
    }
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    const double done = p.fraction - stage_start_fraction_;
    const std::int64_t steps = p.step - stage_start_step_;
    ProgressReport r{p, elapsed > 0 && steps > 0 ? static_cast<double>(steps) / elapsed : NAN,
                     done > 0.01 ? elapsed * (1.0 - p.fraction) / done : NAN};
    control_.progress(r);
  }

 private:
  RunControl& control_;
  std::chrono::steady_clock::time_point stage_start_;
  std::optional<dss::Stage> stage_;  // none before the first report
  std::int64_t stage_start_step_ = 0;
  double stage_start_fraction_ = 0.0;
};

// Runs (or goes on with) `run` to its end, a stop or a failure; writes summary.json and, at the
// end, the figures. Returns the exit code.
int drive(dss::DssRun& run, ControlledRecorder& recorder, RunControl& control,
          const std::string& dir, dss::Stage last_stage) {
  results::RunStats stats;
  stats.threads = omp_get_max_threads();
  stats.version = dssdem::kVersion;
  int code = 0;
  std::string stopped;
  // The control hears when stepping ends however it ends.
  struct Stepping {
    RunControl& c;
    explicit Stepping(RunControl& control) : c(control) { c.stepping(true); }
    ~Stepping() { c.stepping(false); }
  };
  try {
    Stepping stepping(control);
    run.run_all(last_stage);
  } catch (const dss::SimulationFailure& e) {
    stats.status = std::string("failed: ") + e.what();
    stopped = fmt::format(
        "the simulation failed: {}; the history so far is in {}/history.csv and the last "
        "checkpoint (if any) in {}",
        e.what(), dir, results::checkpoint_dir(dir));
    code = 3;
  } catch (const RunStopped& e) {
    stats.status =
        fmt::format("interrupted at step {}: continue with `dssdem resume {}`", e.step, dir);
    stopped = fmt::format(
        "interrupted ({}) at step {}: checkpoint written to {}; continue the run with: dssdem "
        "resume {}",
        e.reason, e.step, e.checkpoint, dir);
    code = 130;
  }
  if (code == 0 && !run.position().finished) {
    stats.status = fmt::format("stopped after the {} stage: continue with `dssdem resume {}`",
                               stage_label(last_stage), dir);
  }
  control.end_progress();
  stats.wall_seconds = recorder.wall_seconds();
  recorder.write_summary(run, stats);
  if (code != 0) {
    recorder.on_message(stopped);
    return code;
  }
  if (!run.position().finished) {  // stopped after a stage: no shear curves to draw yet
    recorder.on_message(fmt::format("{} in {}: results so far in {}", stats.status,
                                    format_duration(stats.wall_seconds), dir));
    return 0;
  }
  // The figures of the run (report.html included) in DIR/figures; a missing plotting tool costs
  // the figures, not the results.
  try {
    report::ReportOptions ro;
    ro.run_dirs = {dir};
    report::make_report(ro);
  } catch (const std::exception& e) {
    recorder.on_message(std::string("warning: the figures could not be drawn: ") + e.what());
  }
  recorder.on_message(fmt::format("done in {}: results in {} (figures in {}/figures)",
                                  format_duration(stats.wall_seconds), dir, dir));
  return 0;
}

}  // namespace

int start_run(const dss::CaseSpec& spec, const std::string& source, const DriveOptions& o,
              RunControl& control) {
  results::start_run_folder(o.out_dir, spec, o.force);
  ControlledRecorder recorder(o.out_dir, o.checkpoint_every_s, spec, control);
  const bool rained = spec.generation.method == dss::GenerationMethod::pluviation;
  recorder.on_message(fmt::format(
      "dssdem {} run {}: case {}, {}, scale {}, {} threads; results in {}", dssdem::kVersion,
      source, spec.id, rained ? "pluviated" : fmt::format("{} balls", spec.specimen.n_balls),
      spec.scale, omp_get_max_threads(), o.out_dir));
  for (const std::string& w : results::time_step_warnings(spec))
    recorder.on_message("warning: " + w);
  dss::DssRun run(spec, recorder);
  return drive(run, recorder, control, o.out_dir, o.stop_after.value_or(dss::Stage::shear));
}

int resume_run_in(const DriveOptions& o, RunControl& control) {
  if (!std::filesystem::is_directory(o.out_dir)) {
    throw io::InputError(fmt::format(
        "{}: no such results folder, expected the --out folder of a `dssdem run`", o.out_dir));
  }
  std::string path;
  std::vector<std::string> skipped;
  results::Checkpoint c = results::read_newest_checkpoint(o.out_dir, path, skipped);
  const dss::CaseSpec spec = c.spec;
  ControlledRecorder recorder(o.out_dir, o.checkpoint_every_s, spec, control, &c.results);
  for (const std::string& s : skipped) recorder.on_message("resume: passed over " + s);
  const dss::RunPosition pos = c.run.position;
  recorder.on_message(fmt::format(
      "dssdem {} resume {}: case {} from {} ({} stage{}, step {}), {} threads; history.csv cut "
      "to its {} bytes at the checkpoint",
      dssdem::kVersion, o.out_dir, spec.id, path, stage_label(pos.stage),
      pos.finished ? ", finished" : "", c.sim->step_count(), omp_get_max_threads(),
      c.results.history_bytes));
  dss::DssRun run(spec, recorder, std::move(c.run), std::move(c.sim));
  return drive(run, recorder, control, o.out_dir, o.stop_after.value_or(dss::Stage::shear));
}

}  // namespace cli
