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
  // Go on from the newest checkpoint in out_dir (`dssdem resume`, with resume_args) instead of
  // starting over; where out_dir holds no checkpoint (e.g. on another node) the run starts over.
  bool resume = false;
  std::vector<std::string> resume_args;  // e.g. {"--stop-after", "consolidate"}
};

// A run ended by itself (success, bad input, a failed simulation), rather than being stopped
// (interrupted: 130; killed: 128 + signal; not started: 127 or -1): running it again would end
// the same way.
inline bool ended_by_itself(int exit_code) {
  return exit_code >= 0 && exit_code < 127;
}

struct RunOutcome {
  int exit_code = -1;  // the child's exit code; 128 + signal when killed
  int rank = 0;        // the MPI rank that ran it (0 without MPI)
  double wall_seconds = 0.0;
};

}  // namespace study
