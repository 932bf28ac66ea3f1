// `dssdem run CASE.toml` and `dssdem check CASE.toml`.
#pragma once

#include <optional>
#include <string>

#include "dss/case_spec.hpp"

namespace cli {

struct RunOptions {
  std::string case_file;
  std::string out_dir;  // default: results/<id>
  std::optional<double> scale;
  std::optional<double> gamma_max_pct;
  bool force = false;
  bool quiet = false;               // no progress line (sweep children)
  bool notes = true;                // say what load_case adjusted (off for calibrate's checks)
  double checkpoint_every_s = 300;  // wall seconds between checkpoints (0: stage ends only)
};

struct ResumeOptions {
  std::string dir;
  bool quiet = false;
  double checkpoint_every_s = 300;
};

// Reads the case and applies the command-line overrides (throws io::InputError).
dss::CaseSpec load_case(const RunOptions& options);

int run_case(const RunOptions& options);
int check_case(const RunOptions& options);
// `dssdem resume DIR`: continues the run of DIR from its newest valid checkpoint.
int resume_run(const ResumeOptions& options);

}  // namespace cli
