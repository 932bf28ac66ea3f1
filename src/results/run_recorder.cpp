#include "results/run_recorder.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "results/case_config.hpp"
#include "results/force_chains.hpp"
#include "results/grading_files.hpp"
#include "results/specimen_csv.hpp"

namespace results {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

HistoryWriter open_history(const std::string& dir, const ResultsState* resumed) {
  const std::string path = dir + "/history.csv";
  return resumed ? HistoryWriter(path, resumed->history_bytes) : HistoryWriter(path);
}

}  // namespace

void start_run_folder(const std::string& dir, const dss::CaseSpec& spec, bool force) {
  if (!force && std::filesystem::exists(checkpoint_dir(dir))) {
    throw io::InputError(fmt::format(
        "{}: the results folder holds a run's checkpoint; continue that run with `dssdem resume "
        "{}`, or pass --force to start again (the checkpoint is then removed)",
        dir, dir));
  }
  io::prepare_output_dir(dir, force);
  remove_checkpoints(dir);
  // A given specimen's balls and a gradation file copied into the folder, which the folder's
  // case.toml names.
  dss::CaseSpec here = spec;
  if (!spec.specimen.balls.empty()) {
    write_specimen_csv(dir + "/" + kGivenBallsFile, spec.specimen.balls);
    here.specimen.balls_file = kGivenBallsFile;
  }
  if (spec.specimen.grading.form == dss::SizeForm::gradation_file) {
    copy_gradation_file(spec.specimen.grading.file, dir + "/" + kGradationCopyFile);
    here.specimen.grading.file = kGradationCopyFile;
  }
  io::write_file_atomically(dir + "/case.toml", case_to_toml(here));
}

RunRecorder::RunRecorder(const std::string& dir, bool vtk, double checkpoint_every_s,
                         const dss::CaseSpec& spec, const ResultsState* resumed)
    : dir_(dir),
      history_(open_history(dir, resumed)),
      log_(dir + "/log.txt", resumed != nullptr),
      vtk_(vtk),
      series_(dir + "/vtk/snapshots.pvd"),
      start_(std::chrono::steady_clock::now()),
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

void RunRecorder::on_sample(const dss::Sample& s) {
  history_.write(s);
}

void RunRecorder::on_safe_point(const dss::DssRun& run, bool stage_end) {
  if (!stage_end) {
    // A clock read every 16 steps is enough for an interval of seconds.
    if (checkpoint_every_s_ <= 0.0 || ++safe_points_ % 16 != 0) return;
    if (seconds_since(last_checkpoint_) < checkpoint_every_s_) return;
  }
  save_checkpoint(run);
}

std::string RunRecorder::save_checkpoint(const dss::DssRun& run) {
  ResultsState r;
  r.history_bytes = history_.bytes();
  r.vtk_series_entries = series_.size();
  r.wall_seconds = wall_seconds();
  r.sessions = sessions_;
  const std::string path =
      write_checkpoint(dir_, run.simulation().step_count(),
                       encode_checkpoint(spec_, run.state(), run.simulation(), r));
  last_checkpoint_ = std::chrono::steady_clock::now();
  log_.line(fmt::format("checkpoint: {} ({} stage, step {})", path,
                        dss::stage_name(run.position().stage), run.simulation().step_count()));
  return path;
}

double RunRecorder::wall_seconds() const {
  return wall_before_ + seconds_since(start_);
}

void RunRecorder::on_snapshot(const dem::Simulation& sim, double gamma) {
  const std::string label = fmt::format("gamma_{:.2f}pct", 100.0 * gamma);
  std::filesystem::create_directories(dir_ + "/forcechains");
  const io::SnapshotSlab slab = io::SnapshotSlab::of_thickness(spec_.output.snapshot_slab_m);
  write_force_chains(sim, dir_ + "/forcechains/" + force_chain_file_name(100.0 * gamma), slab);
  if (vtk_) {
    std::filesystem::create_directories(dir_ + "/vtk");
    io::write_vtk_snapshot(sim, dir_ + "/vtk", label,
                           {{"gamma_pct", 100.0 * gamma}, {"time_s", sim.time_s()}}, slab);
    series_.add_snapshot(sim.time_s(), label);
    series_.write();
  }
  on_message(fmt::format(
      "snapshot at gamma {:.2f} %: forcechains/{}{}{}", 100.0 * gamma,
      force_chain_file_name(100.0 * gamma), vtk_ ? ", vtk/" + label + "_*.vtp" : "",
      slab.whole()
          ? ""
          : fmt::format(" (the balls within {:.3g} mm of y = 0)", slab.half_thickness_m * 1e3)));
}

void RunRecorder::on_stage_end(const dss::DssRun& run, dss::Stage ended) {
  if (ended == dss::Stage::generate && spec_.specimen.graded()) {
    write_specimen_grading(dir_ + "/" + kSpecimenGradingFile, run.simulation());
    on_message(
        fmt::format("generate: the specimen's grading (a sieve analysis of its balls) "
                    "written to {}",
                    kSpecimenGradingFile));
  }
  if (!spec_.output.balls_csv || ended == dss::Stage::shear) return;
  const std::string name =
      ended == dss::Stage::generate ? kGeneratedBallsFile : kConsolidatedBallsFile;
  write_specimen_csv(dir_ + "/" + name, run.simulation());
  on_message(fmt::format("{}: the specimen's balls written to {} (a [specimen] balls_file)",
                         dss::stage_name(ended), name));
}

void RunRecorder::on_message(const std::string& text) {
  log_.line(text);
}

void RunRecorder::write_summary(const dss::DssRun& run, const RunStats& stats) const {
  if (!run.started()) return;
  io::write_file_atomically(dir_ + "/summary.json", summary_json(run, stats).dump(2) + "\n");
}

}  // namespace results
