// `dssdem sweep CASES... [--out DIR] [--seeds N]`: runs several cases (each once, or once per
// seed), each run as its own `dssdem run` process (so a failing run cannot take the others
// down), as many at once as the cores allow, and gathers their summaries into DIR/sweep.csv
// (with --seeds, their spread into DIR/sweep-stats.csv). Run again on the same folder, a sweep
// goes on where it stopped (study/sweep_ledger.hpp). Under `mpirun -np N` (or srun) the cases are
// spread over the ranks and gathered on rank 0 (study/run_pool.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/interrupt.hpp"
#include "cli/option_checks.hpp"
#include "cli/run_command.hpp"
#include "cli/verbs.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "results/case_config.hpp"
#include "results/checkpoint.hpp"
#include "results/run_outputs.hpp"
#include "study/child_runs.hpp"
#include "study/mpi_session.hpp"
#include "study/run_pool.hpp"
#include "study/seed_list.hpp"
#include "study/seed_statistics.hpp"
#include "study/sweep_ledger.hpp"
#include "study/sweep_table.hpp"

namespace cli {

namespace {

struct SweepOptions {
  std::vector<std::string> inputs;
  std::string out_dir = "results/sweep";
  std::optional<double> scale;
  std::optional<double> gamma_max_pct;
  int jobs = 0;  // 0: cores / threads per case
  int threads_per_case = 1;
  std::string seeds_text;                // --seeds as given
  std::vector<std::int64_t> seeds;       // empty: each case once, with its own seed
  std::optional<dss::Stage> stop_after;  // --stop-after
  bool force = false;
};

// The case files named, a folder standing for its *.toml files in name order.
std::vector<std::string> collect_cases(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> cases;
  for (const std::string& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in)) {
        if (e.path().extension() == ".toml") found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty())
        throw io::InputError(fmt::format("{}: no .toml case files in this folder", in));
      cases.insert(cases.end(), found.begin(), found.end());
    } else if (fs::exists(in)) {
      cases.push_back(in);
    } else {
      throw io::InputError(fmt::format("{}: no such case file or folder", in));
    }
  }
  return cases;
}

// The runs of the sweep: each case once, or once per seed (DIR/<id>/seed-<s>); `run_ids` gets
// each run's case id.
std::vector<study::RunRequest> plan_runs(const SweepOptions& o,
                                         const std::vector<std::string>& cases,
                                         const std::vector<std::string>& ids,
                                         std::vector<std::string>& run_ids) {
  std::vector<std::string> shared;
  if (o.scale) shared.insert(shared.end(), {"--scale", fmt::format("{}", *o.scale)});
  if (o.gamma_max_pct)
    shared.insert(shared.end(), {"--gamma-max", fmt::format("{}", *o.gamma_max_pct)});
  std::vector<std::string> resume_args;
  if (o.stop_after) resume_args = {"--stop-after", dss::stage_name(*o.stop_after)};
  shared.insert(shared.end(), resume_args.begin(), resume_args.end());
  std::vector<study::RunRequest> requests;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    study::RunRequest r;
    r.case_file = cases[k];
    r.case_text = study::read_text_file(cases[k]);
    r.run_args = shared;
    r.resume_args = resume_args;
    if (o.seeds.empty()) {
      r.label = ids[k];
      r.out_dir = o.out_dir + "/" + ids[k];
      requests.push_back(r);
      run_ids.push_back(ids[k]);
      continue;
    }
    for (const std::int64_t seed : o.seeds) {
      study::RunRequest rs = r;
      rs.label = fmt::format("{} seed {}", ids[k], seed);
      rs.out_dir = fmt::format("{}/{}/seed-{}", o.out_dir, ids[k], seed);
      rs.run_args.insert(rs.run_args.end(), {"--seed", std::to_string(seed)});
      requests.push_back(std::move(rs));
      run_ids.push_back(ids[k]);
    }
  }
  return requests;
}

// "e_c 0.678 ± 0.004 (0.672 to 0.683)" for the columns a reader looks at first.
void print_seed_statistics(const std::vector<study::CaseStats>& stats) {
  for (const study::CaseStats& cs : stats) {
    std::string line =
        fmt::format("sweep: {}: {} of {} seeds completed", cs.case_id, cs.completed, cs.runs);
    for (const study::ColumnStats& c : cs.columns) {
      if (c.n == 0 || (c.column != "e_c" && c.column != "e_c_global" && c.column != "k0" &&
                       c.column != "k0_wall" && c.column != "sigma_zz_c_kPa" &&
                       c.column != "peak_stress_ratio")) {
        continue;
      }
      line += fmt::format("; {} {:.4g} ± {:.2g} ({:.4g} to {:.4g})", c.column, c.mean, c.sd, c.min,
                          c.max);
    }
    fmt::print(stderr, "{}\n", line);
  }
}

int run_sweep(const SweepOptions& o) {
  // Under mpirun or srun, ranks other than 0 only run what rank 0 hands them.
  const std::unique_ptr<study::MpiSession> mpi = study::MpiSession::start_if_launched();
  const study::PoolOptions pool_options{o.jobs, o.threads_per_case};
  if (mpi && mpi->rank() != 0) return study::serve_runs(*mpi, pool_options);
  study::RunPool pool(pool_options, mpi.get());
  const std::vector<std::string> cases = collect_cases(o.inputs);
  // Check every case before running any, so a typo in the last one is found at once.
  std::vector<std::string> ids;
  for (const std::string& c : cases) {
    RunOptions ro;
    ro.case_file = c;
    ro.scale = o.scale;
    ro.gamma_max_pct = o.gamma_max_pct;
    const dss::CaseSpec spec = load_case(ro);
    const std::string& id = spec.id;
    if (!o.seeds.empty() && !spec.specimen.balls_file.empty()) {
      // The seed only places balls at random: every seed would run the same specimen, to the
      // same bits, and the statistics would show a spread of zero.
      throw io::InputError(fmt::format(
          "{}: --seeds with a case that starts from a balls_file (\"{}\"): the seed places the "
          "balls at random, so every seed would run the same specimen; sweep without --seeds, "
          "or give each seed its own case and balls file",
          c, spec.specimen.balls_file));
    }
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
      throw io::InputError(fmt::format("{}: case id \"{}\" appears twice in the sweep", c, id));
    }
    ids.push_back(id);
  }
  std::vector<std::string> run_ids;
  std::vector<study::RunRequest> requests = plan_runs(o, cases, ids, run_ids);

  // A folder that holds an earlier sweep goes on from where it stopped; --force starts over.
  if (o.force) std::filesystem::remove(o.out_dir + "/" + study::SweepLedger::kFileName);
  study::SweepLedger ledger(o.out_dir);
  if (!ledger.found()) io::prepare_output_dir(o.out_dir, o.force);
  std::vector<study::RunOutcome> outcomes(requests.size());
  std::vector<std::size_t> to_run;
  std::size_t kept = 0, resumed = 0;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (const std::optional<study::RunOutcome> before = ledger.ended(requests[k])) {
      outcomes[k] = *before;
      ++kept;
      continue;
    }
    // Entered as started: it goes on from its checkpoint where it wrote one, else starts over.
    requests[k].resume =
        ledger.started(requests[k]) && results::has_checkpoint(requests[k].out_dir);
    resumed += requests[k].resume ? 1 : 0;
    to_run.push_back(k);
  }
  fmt::print(stderr, "sweep: {} cases, {} runs, {}; results in {}\n", cases.size(), requests.size(),
             pool.describe(), o.out_dir);
  if (ledger.found()) {
    fmt::print(stderr,
               "sweep: going on with the sweep in {}: {} runs ended before and are kept, {} "
               "to go on from their checkpoints, {} to start\n",
               o.out_dir, kept, resumed, to_run.size() - resumed);
  }
  std::vector<study::RunRequest> batch;
  for (const std::size_t k : to_run) {
    ledger.mark_started(requests[k]);
    batch.push_back(requests[k]);
  }

  InterruptGuard guard;  // Ctrl-C or SIGTERM: the runs checkpoint, the table is still written
  const std::vector<study::RunOutcome> ran = pool.run(
      batch,
      [&](std::size_t b, const study::RunOutcome& r) {
        ledger.mark_ended(batch[b], r);
        fmt::print(stderr, "sweep: {} finished with exit code {}{} (output in {}.out)\n",
                   batch[b].label, r.exit_code,
                   mpi ? fmt::format(" on rank {}", r.rank) : std::string(), batch[b].out_dir);
      },
      [] { return interrupt_signal() != 0; });
  for (std::size_t b = 0; b < to_run.size(); ++b) outcomes[to_run[b]] = ran[b];

  std::vector<nlohmann::json> summaries;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    nlohmann::json s = study::read_run_summary(requests[k].out_dir);
    s["case_id"] = run_ids[k];
    s["case_file"] = requests[k].case_file;
    s["exit_code"] = outcomes[k].exit_code;
    s["rank"] = outcomes[k].rank;
    summaries.push_back(s);
  }
  const std::vector<std::string> cols = study::sweep_columns(summaries);
  io::write_file_atomically(o.out_dir + "/sweep.csv", study::sweep_csv(summaries, cols));
  if (!o.seeds.empty()) {
    const std::vector<study::CaseStats> stats = study::seed_statistics(summaries, cols);
    io::write_file_atomically(o.out_dir + "/sweep-stats.csv", study::seed_statistics_csv(stats));
    print_seed_statistics(stats);
  }
  if (interrupt_signal() != 0) {
    const auto ended = std::count_if(
        outcomes.begin(), outcomes.end(),
        [](const study::RunOutcome& r) { return study::ended_by_itself(r.exit_code); });
    fmt::print(stderr,
               "sweep: interrupted with {} of {} runs ended (table so far in {}/sweep.csv); run "
               "the same command again to go on: ended runs are kept, stopped ones go on from "
               "their checkpoints\n",
               ended, requests.size(), o.out_dir);
    return 130;
  }
  const bool all_ok = std::all_of(outcomes.begin(), outcomes.end(),
                                  [](const study::RunOutcome& r) { return r.exit_code == 0; });
  fmt::print(stderr, "sweep: table in {}/sweep.csv{}; {}\n", o.out_dir,
             o.seeds.empty()
                 ? ""
                 : fmt::format(", statistics over seeds in {}/sweep-stats.csv", o.out_dir),
             all_ok ? "every run completed" : "some runs FAILED (see exit_code)");
  return all_ok ? 0 : 3;
}

}  // namespace

Verb add_sweep_verb(CLI::App& app, CommonOptions&) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run several DSS cases and tabulate their summaries");
  cmd->add_option("CASES", o->inputs, "Case files or folders of case files")->required();
  cmd->add_option("--out", o->out_dir, "Results folder (one subfolder per case, plus sweep.csv)");
  cmd->add_option("--scale", o->scale, "Scale every case (see run --scale)");
  cmd->add_option("--gamma-max", o->gamma_max_pct, "Final shear strain of every case, %");
  cmd->add_option("--jobs", o->jobs,
                  "Cases run at once on each rank (default: its cores / threads per case)")
      ->check(integer_in(1));
  cmd->add_option("--threads-per-case", o->threads_per_case, "Threads of each run (default 1)")
      ->check(integer_in(1));
  cmd->add_option(
      "--seeds", o->seeds_text,
      "Run each case once per seed: N (seeds 1 to N), A-B or A,B,C; adds sweep-stats.csv (mean, "
      "sd, min, max over the seeds)");
  add_stop_after_option(cmd, o->stop_after);
  cmd->add_flag("--force", o->force,
                "Start over in an existing results folder (without it, a sweep's folder is "
                "continued: ended runs are kept, stopped ones resumed)");
  return {cmd,
          [o] {
            if (!o->seeds_text.empty()) o->seeds = study::parse_seeds(o->seeds_text);
            return run_sweep(*o);
          },
          "dssdem sweep cases/paper/ --seeds 5 --out results/table2"};
}

}  // namespace cli
