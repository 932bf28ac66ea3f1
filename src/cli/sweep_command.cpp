// `dssdem sweep CASES... [--out DIR]`: runs several cases, each as its own `dssdem run` process
// (so a failing case cannot take the others down), as many at once as the cores allow, and
// gathers their summaries into DIR/sweep.csv.
#include <fcntl.h>
#include <fmt/format.h>
#include <omp.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"
#include "cli/verbs.hpp"
#include "io/case_config.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "io/run_outputs.hpp"

extern char** environ;

namespace cli {

namespace {

struct SweepOptions {
  std::vector<std::string> inputs;
  std::string out_dir = "results/sweep";
  std::optional<double> scale;
  std::optional<double> gamma_max_pct;
  int jobs = 0;              // 0: cores / threads per case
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
      if (found.empty()) throw io::InputError(fmt::format("{}: no .toml case files in this folder", in));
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
  std::vector<std::string> cols = {"case_id", "n_balls", "e_c", "e_c_global", "sigma_zz_c_kPa",
      "k0", "k0_wall", "peak_stress_ratio", "gamma_at_peak_pct", "stress_ratio_at_5pct",
      "eps_v_at_5pct", "k_at_5pct", "steps_total", "wall_seconds", "particle_steps_per_second",
      "threads", "version"};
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
  const int cores = omp_get_num_procs();
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, cores / o.threads_per_case);
  fmt::print(stderr, "sweep: {} cases, {} at a time with {} thread(s) each; results in {}\n",
             cases.size(), jobs, o.threads_per_case, o.out_dir);

  std::map<pid_t, std::size_t> running;
  std::vector<int> exit_code(cases.size(), -1);
  std::size_t next = 0;
  auto launch = [&](std::size_t k) {
    std::vector<std::string> args = {"/proc/self/exe", "run", cases[k], "--out",
                                     o.out_dir + "/" + ids[k], "--threads",
                                     std::to_string(o.threads_per_case), "--quiet", "--force"};
    if (o.scale) args.insert(args.end(), {"--scale", fmt::format("{}", *o.scale)});
    if (o.gamma_max_pct) args.insert(args.end(), {"--gamma-max", fmt::format("{}", *o.gamma_max_pct)});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = o.out_dir + "/" + ids[k] + ".out";
    posix_spawn_file_actions_addopen(&actions, 2, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 2, 1);
    pid_t pid = 0;
    const int err = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) throw std::runtime_error(fmt::format("cannot start a run for {}: {}", cases[k], strerror(err)));
    running[pid] = k;
    fmt::print(stderr, "sweep: started {} (output in {})\n", ids[k], out);
  };
  while (next < cases.size() || !running.empty()) {
    while (next < cases.size() && static_cast<int>(running.size()) < jobs) launch(next++);
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const std::size_t k = running[pid];
    running.erase(pid);
    exit_code[k] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    fmt::print(stderr, "sweep: {} finished with exit code {}\n", ids[k], exit_code[k]);
  }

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
  cmd->add_option("--jobs", o->jobs, "Cases run at once (default: cores / threads per case)")->check(CLI::PositiveNumber);
  cmd->add_option("--threads-per-case", o->threads_per_case, "Threads of each run (default 1)")->check(CLI::PositiveNumber);
  cmd->add_flag("--force", o->force, "Write over an existing results folder");
  return {cmd, [o] { return run_sweep(*o); }};
}

}  // namespace cli
