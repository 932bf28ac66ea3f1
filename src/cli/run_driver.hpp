// Running a DSS case into a results folder, for whoever starts it: the command line (`dssdem run`,
// `resume`) and the Python module (dssdem.run, dssdem.resume) drive the same code, so that a run
// gives the same files bit for bit whichever starts it. What differs is behind RunControl: how
// progress is shown, where messages go and how a run is asked to stop.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dss/case_spec.hpp"
#include "dss/dss_run.hpp"
#include "dss/sample.hpp"

namespace cli {

// Where a run is at, for a progress display.
struct ProgressReport {
  dss::RunProgress progress;
  // Over the stage since its first report; NaN at that report (no step of the stage timed yet).
  double steps_per_s = 0.0;
  // NaN until 1 % of the stage is done since its first report.
  double stage_eta_s = 0.0;
};

class RunControl {
 public:
  virtual ~RunControl() = default;
  // Called between two steps (every step: keep it cheap). Non-empty: the run writes a checkpoint
  // and stops with exit code 130; the text says why (e.g. "signal 2").
  virtual std::string stop_reason() = 0;
  // The run's messages (they also go into log.txt).
  virtual void message(const std::string& text) = 0;
  // Called every few hundred steps.
  virtual void progress(const ProgressReport&) {}
  // Each row of history.csv, as it is written.
  virtual void sample(const dss::Sample&) {}
  // Ends a live progress display before a message or at the end.
  virtual void end_progress() {}
  // Called with true before the run's first step and with false after its last one (or its
  // failure): the command line catches Ctrl-C only in between, so that it ends the program at
  // once elsewhere.
  virtual void stepping(bool /*on*/) {}
};

struct DriveOptions {
  std::string out_dir;
  bool force = false;               // a new run only: write over an existing results folder
  double checkpoint_every_s = 300;  // wall seconds between checkpoints (0: stage ends only)
  std::optional<dss::Stage> stop_after;
};

// A new run of `spec` (read from `source`, named in the log) into options.out_dir. Returns the
// exit code: 0 done (or stopped after a stage), 3 the simulation failed, 130 stopped by the
// control; throws io::InputError for a folder it may not use.
int start_run(const dss::CaseSpec& spec, const std::string& source, const DriveOptions& options,
              RunControl& control);

// Goes on with the run of options.out_dir from its newest valid checkpoint.
int resume_run_in(const DriveOptions& options, RunControl& control);

}  // namespace cli
