// `dssdem calibrate SPEC.toml [--out DIR]`: fits case parameters (ball stiffness, friction, ...) to
// lab DSS tests (docs/CALIBRATION.md). Under `mpirun -np N` (or srun) the runs are spread over the
// ranks, rank 0 running the optimiser and gathering the results.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "cli/option_checks.hpp"
#include "cli/run_command.hpp"
#include "cli/verbs.hpp"
#include "io/input_error.hpp"
#include "results/run_outputs.hpp"
#include "study/calibration.hpp"
#include "study/calibration_spec.hpp"
#include "study/mpi_session.hpp"
#include "study/run_pool.hpp"

namespace cli {

namespace {

struct CalibrateOptions {
  std::string spec_file;
  std::string out_dir;  // default: results/calibrate-<spec file's stem>
  int jobs = 0;
  int threads_per_run = 1;
  bool force = false;
};

// Every run's case must pass `dssdem run`'s own checks (scale and strain applied) at every corner
// of the box, so a bad bound is found now rather than as failed runs later.
void check_runs_are_valid(const study::CalibrationSpec& spec) {
  namespace fs = std::filesystem;
  const std::string path =
      (fs::temp_directory_path() / fmt::format("dssdem-calibrate-check-{}.toml", getpid()))
          .string();
  struct Remove {
    std::string p;
    ~Remove() {
      std::error_code ec;
      fs::remove(p, ec);
    }
  } remove{path};
  for (const std::vector<double>& x : study::box_check_points(spec)) {
    for (const study::LabEntry& lab : spec.labs) {
      io::write_file_atomically(
          path, study::run_case_text(spec, x, lab, spec.seeds.front(), spec.base_id + "-check"));
      RunOptions ro;
      ro.case_file = path;
      ro.scale = spec.scale;
      ro.gamma_max_pct = spec.gamma_max_pct;
      ro.notes = false;
      try {
        load_case(ro);
      } catch (const io::InputError& e) {
        std::string at;
        for (std::size_t k = 0; k < x.size(); ++k)
          at += fmt::format("{}{} = {}", k ? ", " : "", spec.parameters[k].name, x[k]);
        throw io::InputError(fmt::format(
            "{}: with {} and lab test {} ({} kPa) the case {} is refused: {}; "
            "expected bounds within which every run is valid",
            spec.file, at, lab.test.test_id, lab.test.sigma_zz_c_kPa, spec.base_case, e.what()));
      }
    }
  }
}

int run_calibrate(const CalibrateOptions& o) {
  const std::unique_ptr<study::MpiSession> mpi = study::MpiSession::start_if_launched();
  const study::PoolOptions pool_options{o.jobs, o.threads_per_run};
  if (mpi && mpi->rank() != 0) return study::serve_runs(*mpi, pool_options);
  study::RunPool pool(pool_options, mpi.get());
  const study::CalibrationSpec spec = study::read_calibration_spec(o.spec_file);
  check_runs_are_valid(spec);
  study::CalibrationOptions co;
  co.out_dir = o.out_dir.empty()
                   ? "results/calibrate-" + std::filesystem::path(o.spec_file).stem().string()
                   : o.out_dir;
  co.force = o.force;
  return study::calibrate(spec, co, pool);
}

}  // namespace

Verb add_calibrate_verb(CLI::App& app, CommonOptions&) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Fit case parameters (K, F, ...) to lab DSS tests");
  cmd->add_option("SPEC", o->spec_file, "Calibration spec (TOML, see docs/CALIBRATION.md)")
      ->required();
  cmd->add_option("--out", o->out_dir,
                  "Results folder (default results/calibrate-<spec name>); "
                  "rerunning into it resumes");
  cmd->add_option("--jobs", o->jobs, "Runs at once on each rank (default: cores / threads per run)")
      ->check(integer_in(1));
  cmd->add_option("--threads-per-run", o->threads_per_run, "Threads of each run (default 1)")
      ->check(integer_in(1));
  cmd->add_flag("--force", o->force, "Start over in a folder that holds something else");
  return {cmd, [o] { return run_calibrate(*o); },
          "dssdem calibrate cases/calibration/glass-beads-table1.toml"};
}

}  // namespace cli
