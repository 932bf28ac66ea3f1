// RunRecorder: the files a DSS run writes into its results folder (docs/RELIABILITY.md):
// history.csv (a row per sample), log.txt (the run's messages), the checkpoints (every
// checkpoint_every_s of wall time and at each stage's end), force chains and VTK snapshots at the
// chosen strains, the specimen's ball CSVs if asked, and summary.json at the end. It is the run's
// observer; the program derives from it to show the progress and to stop on an interrupt.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "dss/case_spec.hpp"
#include "dss/dss_run.hpp"
#include "io/vtk_writer.hpp"
#include "results/checkpoint.hpp"
#include "results/run_outputs.hpp"

namespace results {

// The ball CSVs of a results folder: a given specimen's balls (a copy of its balls_file, which
// the folder's case.toml names), and with [output] balls_csv the specimen at the end of
// generation and of consolidation.
inline constexpr const char* kGivenBallsFile = "balls_given.csv";
inline constexpr const char* kGeneratedBallsFile = "balls_generated.csv";
inline constexpr const char* kConsolidatedBallsFile = "balls_consolidated.csv";

// Makes `dir` ready for a new run and writes its case.toml (and a given specimen's
// balls_given.csv). A folder holding a run's checkpoint is refused (io::InputError: that run may
// be resumed) unless `force`, which removes the old checkpoints so that none can be resumed into
// the new run.
void start_run_folder(const std::string& dir, const dss::CaseSpec& spec, bool force);

class RunRecorder : public dss::RunObserver {
 public:
  // `resumed` is the checkpoint's record of the folder when the run resumes from one: the
  // history is cut back to it and the snapshot series goes on from it.
  RunRecorder(const std::string& dir, bool vtk, double checkpoint_every_s,
              const dss::CaseSpec& spec, const ResultsState* resumed = nullptr);

  void on_sample(const dss::Sample& s) override;
  // A checkpoint at each stage's end and when checkpoint_every_s has passed since the last one.
  void on_safe_point(const dss::DssRun& run, bool stage_end) override;
  // Force chains (for `report`) and, if asked, VTK snapshots (for ParaView).
  void on_snapshot(const dem::Simulation& sim, double gamma) override;
  // With [output] balls_csv, the specimen's balls at the end of generation and of consolidation.
  void on_stage_end(const dss::DssRun& run, dss::Stage ended) override;
  // Into log.txt.
  void on_message(const std::string& text) override;

  // Writes a checkpoint of the run now; returns its path.
  std::string save_checkpoint(const dss::DssRun& run);
  // summary.json, once the run has started (a run refused before its first step has none).
  void write_summary(const dss::DssRun& run, const RunStats& stats) const;
  // Wall time of this run, over all its sessions (a killed session's time after its last
  // checkpoint is lost).
  double wall_seconds() const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  HistoryWriter history_;
  LogWriter log_;
  bool vtk_;
  io::PvdSeries series_;
  std::chrono::steady_clock::time_point start_;
  const dss::CaseSpec& spec_;
  double checkpoint_every_s_;
  std::chrono::steady_clock::time_point last_checkpoint_;
  std::uint64_t safe_points_ = 0;
  double wall_before_ = 0.0;
  std::uint32_t sessions_ = 1;
};

}  // namespace results
