// `dssdem sweep CASES... [--out DIR]`: runs several cases, each as its own `dssdem run` process
// (so a failing case cannot take the others down), as many at once as the cores allow, and
// gathers their summaries into DIR/sweep.csv. Under `mpirun -np N` (or srun) the cases are spread
// over the ranks and gathered on rank 0 (study/run_pool.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/option_checks.hpp"
#include "cli/run_command.hpp"
#include "cli/verbs.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "results/case_config.hpp"
#include "results/run_outputs.hpp"
#include "study/child_runs.hpp"
#include "study/mpi_session.hpp"
#include "study/run_pool.hpp"

namespace cli {

namespace {

struct SweepOptions {
  std::vector<std::string> inputs;
  std::string out_dir = "results/sweep";
  std::optional<double> scale;
  std::optional<double> gamma_max_pct;
  int jobs = 0;  // 0: cores / threads per case
  int threads_per_case = 1;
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

// The contract's summary keys first, in their order, then any others in name order.
std::vector<std::string> sweep_columns(const std::vector<nlohmann::json>& summaries) {
  std::vector<std::string> cols = {"case_id",
                                   "n_balls",
                                   "e_c",
                                   "e_c_global",
                                   "sigma_zz_c_kPa",
                                   "k0",
                                   "k0_wall",
                                   "peak_stress_ratio",
                                   "gamma_at_peak_pct",
                                   "stress_ratio_at_5pct",
                                   "eps_v_at_5pct",
                                   "k_at_5pct",
                                   "steps_total",
                                   "wall_seconds",
                                   "particle_steps_per_second",
                                   "threads",
                                   "version"};
  std::vector<std::string> extra;
  for (const auto& s : summaries) {
    for (const auto& [k, v] : s.items()) {
      if (std::find(cols.begin(), cols.end(), k) == cols.end() &&
          std::find(extra.begin(), extra.end(), k) == extra.end()) {
        extra.push_back(k);
      }
    }
  }
  std::sort(extra.begin(), extra.end());
  cols.insert(cols.end(), extra.begin(), extra.end());
  return cols;
}

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return v.dump();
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
    const std::string id = load_case(ro).id;
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
      throw io::InputError(fmt::format("{}: case id \"{}\" appears twice in the sweep", c, id));
    }
    ids.push_back(id);
  }
  io::prepare_output_dir(o.out_dir, o.force);
  std::vector<study::RunRequest> requests;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    study::RunRequest r;
    r.label = ids[k];
    r.case_file = cases[k];
    r.case_text = study::read_text_file(cases[k]);
    r.out_dir = o.out_dir + "/" + ids[k];
    if (o.scale) r.run_args.insert(r.run_args.end(), {"--scale", fmt::format("{}", *o.scale)});
    if (o.gamma_max_pct)
      r.run_args.insert(r.run_args.end(), {"--gamma-max", fmt::format("{}", *o.gamma_max_pct)});
    requests.push_back(std::move(r));
  }
  fmt::print(stderr, "sweep: {} cases, {}; results in {}\n", cases.size(), pool.describe(),
             o.out_dir);
  std::vector<int> exit_code(cases.size(), -1);
  const std::vector<study::RunOutcome> outcomes =
      pool.run(requests, [&](std::size_t k, const study::RunOutcome& r) {
        fmt::print(stderr, "sweep: {} finished with exit code {}{} (output in {}.out)\n", ids[k],
                   r.exit_code, mpi ? fmt::format(" on rank {}", r.rank) : std::string(),
                   requests[k].out_dir);
      });
  for (std::size_t k = 0; k < cases.size(); ++k) exit_code[k] = outcomes[k].exit_code;

  std::vector<nlohmann::json> summaries;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    nlohmann::json s;
    std::ifstream in(o.out_dir + "/" + ids[k] + "/summary.json");
    if (in) {
      try {
        in >> s;
      } catch (const std::exception&) {
        s = nlohmann::json::object();
      }
    }
    if (!s.is_object()) s = nlohmann::json::object();
    s["case_id"] = ids[k];
    s["case_file"] = cases[k];
    s["exit_code"] = exit_code[k];
    s["rank"] = outcomes[k].rank;
    summaries.push_back(s);
  }
  const std::vector<std::string> cols = sweep_columns(summaries);
  std::string table;
  for (std::size_t c = 0; c < cols.size(); ++c) table += (c ? "," : "") + cols[c];
  table += "\n";
  for (const auto& s : summaries) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      table += (c ? "," : "") + (s.contains(cols[c]) ? csv_cell(s[cols[c]]) : std::string());
    }
    table += "\n";
  }
  io::write_file_atomically(o.out_dir + "/sweep.csv", table);
  const bool all_ok = std::all_of(exit_code.begin(), exit_code.end(), [](int c) { return c == 0; });
  fmt::print(stderr, "sweep: table in {}/sweep.csv; {}\n", o.out_dir,
             all_ok ? "every case completed" : "some cases FAILED (see exit_code)");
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
  cmd->add_flag("--force", o->force, "Write over an existing results folder");
  return {cmd, [o] { return run_sweep(*o); }, "dssdem sweep cases/paper/ --out results/table2"};
}

}  // namespace cli
