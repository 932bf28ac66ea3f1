// RunRequest and RunOutcome: one `dssdem run` that a study (sweep, calibrate) asks for, and what
// became of it. A request carries the case's text as well as its path, so that a rank on another
// node, without the coordinator's files, can still run it.
#pragma once

#include <string>
#include <vector>

namespace study {

struct RunRequest {
  std::string label;      // for messages, e.g. the case id
  std::string case_file;  // the path `dssdem run` reads
  std::string case_text;  // its content; written to case_file where that differs
  std::string out_dir;    // the run's results folder (its output goes to out_dir + ".out")
  std::vector<std::string> run_args;  // more `dssdem run` options, e.g. {"--scale", "0.5"}
};

struct RunOutcome {
  int exit_code = -1;  // the child's exit code; 128 + signal when killed
  int rank = 0;        // the MPI rank that ran it (0 without MPI)
  double wall_seconds = 0.0;
};

}  // namespace study
