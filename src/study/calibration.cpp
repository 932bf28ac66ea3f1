#include "study/calibration.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "report/run_data.hpp"
#include "results/run_outputs.hpp"
#include "study/calibration_report.hpp"
#include "study/case_variant.hpp"
#include "study/child_runs.hpp"
#include "study/evaluation_table.hpp"
#include "study/misfit.hpp"
#include "study/optimiser.hpp"

namespace study {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Unit-box coordinate <-> parameter value (linear, or linear in the logarithm).
double to_value(const Parameter& p, double u) {
  // The ends exactly (exp(log(min)) need not be min).
  if (u <= 0.0) return p.min;
  if (u >= 1.0) return p.max;
  if (p.log_scale) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));
  return p.min + u * (p.max - p.min);
}
double to_unit(const Parameter& p, double x) {
  if (p.log_scale) return (std::log(x) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (x - p.min) / (p.max - p.min);
}

// What a rerun must share with the first run for the table's misfits to stay true: everything
// that goes into a run or into its misfit (not the budget, the bounds or the optimiser).
nlohmann::json fingerprint(const CalibrationSpec& s) {
  nlohmann::json labs = nlohmann::json::array();
  for (const LabEntry& l : s.labs) {
    labs.push_back(
        {{"test_id", l.test.test_id}, {"weight", l.weight}, {"text", read_text_file(l.path)}});
  }
  nlohmann::json params = nlohmann::json::array();
  for (const Parameter& p : s.parameters) params.push_back({{"name", p.name}, {"keys", p.keys}});
  const MisfitSpec& m = s.misfit;
  return {
      {"base_case_text", s.base_case_text},
      {"scale", s.scale ? exact_number(*s.scale) : "none"},
      {"gamma_max_pct", exact_number(s.gamma_max_pct)},
      {"seeds", s.seeds},
      {"labs", labs},
      {"parameters", params},
      {"misfit",
       {exact_number(m.stress_ratio_weight), exact_number(m.stress_ratio_scale),
        exact_number(m.eps_v_weight), exact_number(m.eps_v_scale_pct), exact_number(m.e_c_weight),
        exact_number(m.e_c_scale), m.e_c_from, exact_number(m.gamma_min_pct),
        exact_number(m.failure_misfit), exact_number(m.modulus_weight),
        exact_number(m.modulus_scale), exact_number(m.modulus_gamma_max_pct)}}};
}

class Calibrator {
 public:
  Calibrator(const CalibrationSpec& spec, std::string out_dir, RunPool& pool)
      : spec_(spec),
        out_(std::move(out_dir)),
        pool_(pool),
        table_(out_ + "/evaluations.csv", parameter_names(spec), lab_ids(spec)) {
    for (EvaluationRecord& r : table_.load()) {
      last_index_ = std::max(last_index_, r.index);
      cache_[point_key(r.x)] = records_.size();
      records_.push_back(std::move(r));
    }
  }

  std::size_t previous_evaluations() const { return records_.size(); }
  int new_evaluations() const { return new_evaluations_; }
  int calls() const { return calls_; }
  const std::vector<EvaluationRecord>& records() const { return records_; }

  // Evaluates a batch of points together (their runs all in the pool at once); returns what the
  // optimiser sees: the misfit, or failure_misfit for a failed evaluation.
  std::vector<double> evaluate(const std::vector<std::vector<double>>& xs,
                               const std::string& phase) {
    struct Pending {
      std::size_t record;             // in records_
      std::vector<std::size_t> runs;  // indices into requests
    };
    std::vector<study::RunRequest> requests;
    std::vector<Pending> pending;
    std::map<std::size_t, std::size_t> evaluation_of_run;
    for (const std::vector<double>& x : xs) {
      ++calls_;
      if (cache_.count(point_key(x))) continue;
      EvaluationRecord r;
      r.index = ++last_index_;
      r.phase = phase;
      r.x = x;
      r.dir = fmt::format("evaluations/e{:04d}", r.index);
      Pending p{records_.size(), {}};
      for (const LabEntry& lab : spec_.labs) {
        for (std::uint64_t seed : spec_.seeds) {
          const std::string name = run_name(lab, seed);
          study::RunRequest q;
          q.label = fmt::format("evaluation {} {}", r.index, name);
          q.case_file = fmt::format("{}/{}/{}.toml", out_, r.dir, name);
          q.case_text = run_case_text(spec_, x, lab, seed,
                                      fmt::format("{}-e{:04d}-{}", spec_.base_id, r.index, name));
          q.out_dir = fmt::format("{}/{}/{}", out_, r.dir, name);
          if (spec_.scale)
            q.run_args.insert(q.run_args.end(), {"--scale", exact_number(*spec_.scale)});
          q.run_args.insert(q.run_args.end(), {"--gamma-max", exact_number(spec_.gamma_max_pct)});
          evaluation_of_run[requests.size()] = pending.size();
          p.runs.push_back(requests.size());
          requests.push_back(std::move(q));
        }
      }
      cache_[point_key(x)] = records_.size();
      records_.push_back(std::move(r));
      pending.push_back(std::move(p));
    }
    if (!requests.empty()) {
      std::vector<std::size_t> left(pending.size());
      for (std::size_t k = 0; k < pending.size(); ++k) left[k] = pending[k].runs.size();
      std::vector<RunOutcome> outcomes(requests.size());
      pool_.run(requests, [&](std::size_t k, const RunOutcome& o) {
        outcomes[k] = o;
        const std::size_t e = evaluation_of_run.at(k);
        if (--left[e] == 0) finish(records_[pending[e].record], pending[e].runs, outcomes);
      });
    }
    std::vector<double> f;
    for (const std::vector<double>& x : xs) {
      const EvaluationRecord& r = records_[cache_.at(point_key(x))];
      f.push_back(r.status == "ok" ? r.misfit : spec_.misfit.failure_misfit);
    }
    return f;
  }

 private:
  static std::vector<std::string> parameter_names(const CalibrationSpec& s) {
    std::vector<std::string> v;
    for (const Parameter& p : s.parameters) v.push_back(p.name);
    return v;
  }
  static std::vector<std::string> lab_ids(const CalibrationSpec& s) {
    std::vector<std::string> v;
    for (const LabEntry& l : s.labs) v.push_back(l.test.test_id);
    return v;
  }
  static std::string run_name(const LabEntry& lab, std::uint64_t seed) {
    return fmt::format("{}-s{}", lab.test.test_id, seed);
  }

  // All runs of an evaluation have ended: its misfit, into the table.
  void finish(EvaluationRecord& r, const std::vector<std::size_t>& runs,
              const std::vector<RunOutcome>& outcomes) {
    bool ok = true;
    double weighted = 0.0, weights = 0.0;
    std::size_t run = 0;
    for (const LabEntry& lab : spec_.labs) {
      double m = 0.0, rr = 0.0, rv = 0.0, ec = 0.0, eg = 0.0;
      for (std::uint64_t seed : spec_.seeds) {
        const RunOutcome& o = outcomes[runs[run++]];
        r.wall_seconds = std::max(r.wall_seconds, o.wall_seconds);
        if (o.exit_code != 0) {
          ok = false;
          continue;
        }
        try {
          const report::RunData d =
              report::read_run(fmt::format("{}/{}/{}", out_, r.dir, run_name(lab, seed)));
          const std::optional<double> e_c =
              d.summary_number(spec_.misfit.e_c_from == "global" ? "e_c_global" : "e_c");
          if (!e_c) throw io::InputError("summary.json has no e_c");
          const RunMisfit rm = run_misfit(lab.test, d.shear, *e_c, spec_.misfit);
          m += rm.value;
          rr += rm.stress_ratio_rms;
          rv += rm.eps_v_rms_pct;
          ec += rm.e_c_run;
          eg += rm.modulus_rel_error;
        } catch (const std::exception& e) {
          fmt::print(stderr, "calibrate: evaluation {}: {}\n", r.index, e.what());
          ok = false;
        }
      }
      const double n = static_cast<double>(spec_.seeds.size());
      r.lab_terms.insert(r.lab_terms.end(), {m / n, rr / n, rv / n, ec / n, eg / n});
      weighted += lab.weight * m / n;
      weights += lab.weight;
    }
    r.status = ok ? "ok" : "failed";
    r.misfit = ok ? weighted / weights : kNaN;
    if (!ok) std::fill(r.lab_terms.begin(), r.lab_terms.end(), kNaN);
    table_.append(r);
    ++new_evaluations_;
    std::string values;
    for (std::size_t k = 0; k < r.x.size(); ++k) {
      values += fmt::format("{}{} = {:.5g}", k ? ", " : "", spec_.parameters[k].name, r.x[k]);
    }
    fmt::print(stderr, "calibrate: evaluation {} ({}): {} -> {}\n", r.index, r.phase, values,
               ok ? fmt::format("misfit {:.5g}", r.misfit)
                  : std::string("FAILED (see its runs' .out files)"));
  }

  const CalibrationSpec& spec_;
  std::string out_;
  RunPool& pool_;
  EvaluationTable table_;
  std::vector<EvaluationRecord> records_;
  std::map<std::string, std::size_t> cache_;  // point_key -> records_
  int last_index_ = 0, new_evaluations_ = 0, calls_ = 0;
};

// A Latin hypercube in the unit box: each parameter's range cut into n strata, one point in each.
std::vector<std::vector<double>> latin_hypercube(std::size_t n, std::size_t dims,
                                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<double>> u(n, std::vector<double>(dims));
  for (std::size_t d = 0; d < dims; ++d) {
    std::vector<std::size_t> strata(n);
    for (std::size_t k = 0; k < n; ++k) strata[k] = k;
    std::shuffle(strata.begin(), strata.end(), rng);
    for (std::size_t k = 0; k < n; ++k)
      u[k][d] = (static_cast<double>(strata[k]) + uniform(rng)) / static_cast<double>(n);
  }
  return u;
}

}  // namespace

std::string run_case_text(const CalibrationSpec& spec, const std::vector<double>& x,
                          const LabEntry& lab, std::uint64_t seed, const std::string& id) {
  std::vector<CaseEdit> edits;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    for (const std::string& key : spec.parameters[k].keys) edits.push_back({key, x[k]});
  }
  edits.push_back({"id", id});
  edits.push_back({"consolidation.sigma_zz_kPa", lab.test.sigma_zz_c_kPa});
  edits.push_back({"specimen.seed", static_cast<std::int64_t>(seed)});
  edits.push_back({"output.vtk", false});
  edits.push_back({"output.snapshot_gamma_pct", std::vector<double>{}});
  return edit_case(spec.base_case_text, spec.base_case_path, edits);
}

std::vector<std::vector<double>> box_check_points(const CalibrationSpec& spec) {
  const std::size_t n = spec.parameters.size();
  std::vector<double> start;
  for (const Parameter& p : spec.parameters) start.push_back(p.start);
  std::vector<std::vector<double>> points = {start};
  if (n <= 6) {
    for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
      std::vector<double> x(n);
      for (std::size_t k = 0; k < n; ++k)
        x[k] = (mask >> k & 1) ? spec.parameters[k].max : spec.parameters[k].min;
      points.push_back(x);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      for (double end : {spec.parameters[k].min, spec.parameters[k].max}) {
        std::vector<double> x = start;
        x[k] = end;
        points.push_back(x);
      }
    }
  }
  return points;
}

int calibrate(const CalibrationSpec& spec, const CalibrationOptions& options, RunPool& pool) {
  const std::string& out = options.out_dir;
  const std::string state_path = out + "/calibration-state.json";
  const nlohmann::json print = fingerprint(spec);
  bool resume = false;
  if (fs::exists(state_path)) {
    nlohmann::json previous;
    try {
      previous = nlohmann::json::parse(read_text_file(state_path));
    } catch (const std::exception&) {
      previous = nullptr;
    }
    if (previous == print) {
      resume = true;
    } else if (!options.force) {
      throw io::InputError(
          fmt::format("{}: holds a calibration of another spec (its base case, lab tests, seeds, "
                      "scale, strain, "
                      "parameter keys or misfit differ), expected the same spec to resume; choose "
                      "another --out, "
                      "or --force to start over",
                      out));
    }
  }
  if (resume) {
    io::prepare_output_dir(out, true);
  } else {
    io::prepare_output_dir(out, options.force);
    std::error_code ec;
    fs::remove(out + "/evaluations.csv", ec);
    fs::remove_all(out + "/evaluations", ec);
  }
  io::write_file_atomically(state_path, print.dump(1) + "\n");
  io::write_file_atomically(out + "/spec.toml", read_text_file(spec.file));

  Calibrator cal(spec, out, pool);
  fmt::print(stderr,
             "calibrate: {} parameter(s), {} lab test(s) x {} seed(s) = {} run(s) per evaluation, "
             "budget {} evaluations; {}; results in {}{}\n",
             spec.parameters.size(), spec.labs.size(), spec.seeds.size(),
             spec.labs.size() * spec.seeds.size(), spec.optimiser.max_evaluations, pool.describe(),
             out,
             resume ? fmt::format(" (resuming: {} evaluation(s) already in evaluations.csv)",
                                  cal.previous_evaluations())
                    : std::string());

  const std::size_t n = spec.parameters.size();
  std::vector<double> u_start(n), x_start(n);
  for (std::size_t k = 0; k < n; ++k) {
    x_start[k] = spec.parameters[k].start;
    u_start[k] = to_unit(spec.parameters[k], x_start[k]);
  }
  auto to_x = [&](const std::vector<double>& u) {
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = to_value(spec.parameters[k], u[k]);
    // The start point is given in values: keep it exact rather than through exp(log(.)).
    for (std::size_t k = 0; k < n; ++k) {
      if (u[k] == u_start[k]) x[k] = x_start[k];
    }
    return x;
  };

  // Phase 1: the start and a Latin hypercube, all at once.
  const int budget = spec.optimiser.max_evaluations;
  const int design = std::min(spec.optimiser.initial_design_points, budget);
  std::vector<double> u_best = u_start;
  if (design > 0) {
    std::vector<std::vector<double>> us = {u_start};
    for (const auto& u :
         latin_hypercube(static_cast<std::size_t>(design - 1), n, spec.optimiser.design_seed))
      us.push_back(u);
    std::vector<std::vector<double>> xs;
    for (const auto& u : us) xs.push_back(to_x(u));
    const std::vector<double> f = cal.evaluate(xs, "design");
    const std::size_t best =
        static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
    u_best = us[best];
  }

  // Phase 2: the local optimiser, one evaluation at a time (its runs in parallel).
  std::string stop_reason = "initial design only (budget spent)";
  if (budget - design > 0) {
    OptimiserSettings os;
    os.algorithm = spec.optimiser.algorithm;
    os.max_evaluations = budget - design;
    os.initial_step = spec.optimiser.initial_step;
    os.x_tolerance = spec.optimiser.x_tolerance;
    os.misfit_target = spec.optimiser.misfit_target;
    const OptimiserResult r = minimise(os, u_best, [&](const std::vector<double>& u) {
      return cal.evaluate({to_x(u)}, spec.optimiser.algorithm).front();
    });
    stop_reason = r.stop_reason;
  }

  const std::vector<EvaluationRecord>& records = cal.records();
  const EvaluationRecord* best = nullptr;
  for (const EvaluationRecord& r : records) {
    if (r.status == "ok" && (!best || r.misfit < best->misfit)) best = &r;
  }
  fmt::print(stderr, "calibrate: {}; {} evaluation(s) asked for, {} run now, {} in the table\n",
             stop_reason, cal.calls(), cal.new_evaluations(), records.size());
  if (!best) {
    fmt::print(
        stderr,
        "calibrate: no evaluation completed; see the runs' .out files under {}/evaluations\n", out);
    return 3;
  }
  write_calibration_outputs(spec, out, records, *best, stop_reason, cal.calls(),
                            cal.new_evaluations());
  return 0;
}

}  // namespace study
