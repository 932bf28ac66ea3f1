// Verb: one `dssdem` subcommand, its CLI11 options bound to its own option struct, the action
// that runs it, and a one-line example of its use (listed when `dssdem` runs without a verb).
// Each verb lives in its own file and provides one add_<verb>_verb() function; main() lists them.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

#include "cli/option_checks.hpp"

namespace cli {

struct Verb {
  CLI::App* command = nullptr;
  std::function<int()> run;  // returns the exit code
  std::string example;       // a whole command line, e.g. "dssdem check CASE.toml"
};

// Options every verb shares.
struct CommonOptions {
  int threads = 0;  // 0: all cores
};

// Adds the --threads option to a verb.
inline void add_threads_option(CLI::App* cmd, CommonOptions& common) {
  cmd->add_option("--threads", common.threads, "OpenMP threads (default: all cores)")
      ->check(integer_in(1));
}

Verb add_scene_verb(CLI::App& app, CommonOptions& common);
Verb add_bench_verb(CLI::App& app, CommonOptions& common);
Verb add_report_verb(CLI::App& app, CommonOptions& common);
Verb add_run_verb(CLI::App& app, CommonOptions& common);
Verb add_check_verb(CLI::App& app, CommonOptions& common);
Verb add_resume_verb(CLI::App& app, CommonOptions& common);
Verb add_sweep_verb(CLI::App& app, CommonOptions& common);
Verb add_calibrate_verb(CLI::App& app, CommonOptions& common);
Verb add_lab_from_run_verb(CLI::App& app, CommonOptions& common);

}  // namespace cli
