// `dssdem run CASE.toml` and `dssdem check CASE.toml`.
#pragma once

#include <optional>
#include <string>

#include "dss/case_spec.hpp"

namespace cli {

struct RunOptions {
  std::string case_file;
  std::string out_dir;              // default: results/<id>
  std::optional<double> scale;
  std::optional<double> gamma_max_pct;
  bool force = false;
  bool quiet = false;               // no progress line (sweep children)
  bool notes = true;                // say what load_case adjusted (off for calibrate's checks)
};

// Reads the case and applies the command-line overrides (throws io::InputError).
dss::CaseSpec load_case(const RunOptions& options);

int run_case(const RunOptions& options);
int check_case(const RunOptions& options);

}  // namespace cli
