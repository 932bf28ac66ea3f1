// `dssdem bench`: the engine's speed on a generated dense packing of a given size, so that users
// can see how the cost grows with the ball count (docs/PERFORMANCE.md). The packing and the
// workload are those of bench/compare-lammps, which runs it in LAMMPS (cli/bench_workload.hpp);
// here only the options, the calls and the printing.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/bench_workload.hpp"
#include "cli/option_checks.hpp"
#include "cli/scene_command.hpp"
#include "cli/verbs.hpp"
#include "dem/dense_packing.hpp"
#include "io/input_error.hpp"
#include "io/scene_config.hpp"

namespace cli {

namespace {

struct BenchOptions {
  std::vector<std::int64_t> sizes{1000, 10000, 100000};
  std::int64_t steps = 1000;
  std::string law = "linear";  // linear, hertz_rolling or both
  int repeats = 1;  // timed runs of each packing, each from the same start; the median is shown
  std::uint64_t seed = 1;
  std::string json_file;
  std::string scene_file;
  std::string packing_dir;
  std::string workload = "monodisperse";  // or "polydisperse", "both"
  bool footprint = false;                 // print each entry's arrays, bytes per ball
};

std::vector<BenchWorkload> workloads(const std::string& name) {
  if (name == "polydisperse") return {BenchWorkload::polydisperse};
  if (name == "both") return {BenchWorkload::monodisperse, BenchWorkload::polydisperse};
  return {BenchWorkload::monodisperse};
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void print_header() {
  fmt::print(
      "{:>9} {:>6} {:>3} {:>10} {:>9} {:>8} {:>6} {:>8} {:>4} {:>7} {:>6} {:>7} {:>5} {:>7}\n",
      "balls", "steps", "thr", "p-steps/s", "ns/ball", "ns/cont", "pairs", "rebuild", "reb",
      "B/ball", "step_B", "RSS/b", "Z", "setup_s");
}

void print_row(const BenchResult& r) {
  fmt::print(
      "{:>9} {:>6} {:>3} {:>10.3e} {:>9.1f} {:>8.2f} {:>6.2f} {:>7.1f}% {:>4} {:>7.0f} {:>6.0f} "
      "{:>7.0f} {:>5.2f} {:>7.1f}\n",
      r.balls, r.steps, r.threads, r.particle_steps_per_s, r.ns_per_ball_step, r.ns_per_contact,
      r.pairs_per_ball, 100.0 * r.rebuild_share, r.rebuilds, r.bytes_per_ball,
      r.step_bytes_per_ball, r.peak_rss_bytes_per_ball, r.coordination, r.setup_s);
  std::fflush(stdout);
}

// The arrays behind B/ball, bytes per ball each; "*" marks those a step touches (step_B).
void print_footprint(const BenchResult& r) {
  fmt::print("# footprint of {} ({} balls), bytes per ball, * = touched by every step:\n",
             r.workload, r.balls);
  const double n = static_cast<double>(r.balls);
  for (const dem::MemoryItem& m : r.footprint) {
    if (m.bytes == 0) continue;
    fmt::print("#   {:>8.1f} {} {}\n", static_cast<double>(m.bytes) / n, m.per_step ? '*' : ' ',
               m.name);
  }
  fmt::print("#   {:>8.1f}   total; {:.1f} touched by every step\n", r.bytes_per_ball,
             r.step_bytes_per_ball);
}

nlohmann::json to_json(const BenchResult& r) {
  return {{"workload", r.workload},
          {"balls", r.balls},
          {"steps", r.steps},
          {"threads", r.threads},
          {"seconds", r.seconds},
          {"particle_steps_per_second", r.particle_steps_per_s},
          {"ns_per_ball_step", r.ns_per_ball_step},
          {"ns_per_contact", r.ns_per_contact},
          {"pairs_per_ball", r.pairs_per_ball},
          {"rebuild_share", r.rebuild_share},
          {"rebuilds", r.rebuilds},
          {"bytes_per_ball", r.bytes_per_ball},
          {"step_bytes_per_ball", r.step_bytes_per_ball},
          {"peak_rss_bytes_per_ball", r.peak_rss_bytes_per_ball},
          {"coordination", r.coordination},
          {"solid_fraction", r.solid_fraction},
          {"repeat_seconds", r.repeat_seconds},
          {"setup_seconds", r.setup_s}};
}

int run_bench(const BenchOptions& o) {
  if (!o.packing_dir.empty()) {
    if (o.sizes.size() != 1) {
      throw io::InputError("--write-packing: found " + std::to_string(o.sizes.size()) +
                           " sizes, expected exactly one (--sizes N)");
    }
    if (workloads(o.workload).size() != 1) {
      throw io::InputError("--write-packing: expected one workload, not --workload both");
    }
    const dem::DensePacking pk = bench_packing(workloads(o.workload)[0], o.sizes[0], o.seed);
    write_packing(pk, o.packing_dir);
    fmt::print(stderr, "bench: wrote {} balls to {}/balls.csv ({} relaxation sweeps)\n",
               pk.centre_m.size(), o.packing_dir, pk.sweeps);
    return 0;
  }
  std::vector<BenchResult> results;
  print_header();
  if (!o.scene_file.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    dem::Simulation sim = make_scene_simulation(io::read_scene(o.scene_file));
    const double setup = seconds_since(t0);
    BenchResult r = time_simulation(sim, o.steps);
    r.workload = o.scene_file;
    r.setup_s = setup;
    print_row(r);
    if (o.footprint) print_footprint(r);
    results.push_back(r);
  } else {
    // Every packing first, then the repeats in turns (each workload, law and size once per
    // round), so that a slow spell of the host falls on all of them; each repeat starts from the
    // same state (a copy of the simulation steps on to the same bits).
    struct Entry {
      BenchWorkload workload;
      BenchLaw law;
      std::int64_t size;
      std::unique_ptr<dem::Simulation> start;
      double setup_s, solid_fraction;
      std::vector<BenchResult> runs;
    };
    std::vector<BenchLaw> laws;
    if (o.law != "hertz_rolling") laws.push_back(BenchLaw::linear);
    if (o.law != "linear") laws.push_back(BenchLaw::hertz_rolling);
    std::vector<Entry> entries;
    for (BenchWorkload w : workloads(o.workload)) {
      for (std::int64_t n : o.sizes) {
        const auto t0 = std::chrono::steady_clock::now();
        const dem::DensePacking pk = bench_packing(w, n, o.seed);
        const double setup = seconds_since(t0);
        for (BenchLaw law : laws) {
          auto start = std::make_unique<dem::Simulation>(make_bench_simulation(pk, law));
          entries.push_back({w, law, n, std::move(start), setup, solid_fraction(pk), {}});
        }
      }
    }
    for (int k = 0; k < o.repeats; ++k) {
      for (Entry& e : entries) {
        dem::Simulation sim = *e.start;
        e.runs.push_back(time_simulation(sim, o.steps));
      }
    }
    // The median run's row for each (with every repeat's seconds beside it).
    const bool several = entries.front().workload != entries.back().workload || laws.size() > 1;
    std::optional<std::pair<BenchWorkload, BenchLaw>> shown;
    for (const Entry& e : entries) {
      if (!shown || *shown != std::pair(e.workload, e.law)) {
        if (several || e.workload != BenchWorkload::monodisperse || e.law != BenchLaw::linear) {
          fmt::print("# workload {}, {} law: {}\n", workload_name(e.workload),
                     bench_law_name(e.law),
                     e.workload == BenchWorkload::monodisperse
                         ? "balls of 2 mm"
                         : "balls of 2 to 10 mm, graded by mass evenly in log size");
        }
        shown = std::pair(e.workload, e.law);
      }
      std::vector<BenchResult> by_time = e.runs;
      std::sort(by_time.begin(), by_time.end(),
                [](const BenchResult& a, const BenchResult& b) { return a.seconds < b.seconds; });
      BenchResult r = by_time[by_time.size() / 2];
      r.workload = std::string(workload_name(e.workload)) +
                   (e.law == BenchLaw::hertz_rolling ? "-hertz-rolling" : "");
      r.setup_s = e.setup_s;
      r.solid_fraction = e.solid_fraction;
      for (const BenchResult& x : e.runs) r.repeat_seconds.push_back(x.seconds);
      print_row(r);
      if (o.footprint) print_footprint(r);
      results.push_back(r);
    }
    // The cost per ball of one entry over another's, repeat by repeat (median and range): the
    // polydisperse workload over the monodisperse one, Hertz-Mindlin with rolling over linear.
    const auto print_ratio = [&](const Entry& num, const Entry& den, const std::string& what,
                                 const std::string& which) {
      std::vector<double> ratio;
      for (int k = 0; k < o.repeats; ++k) {
        ratio.push_back(num.runs[k].ns_per_ball_step / den.runs[k].ns_per_ball_step);
      }
      std::sort(ratio.begin(), ratio.end());
      fmt::print(
          "# {} cost per ball and step ({}), {} balls: {:.2f} (range {:.2f}-{:.2f}, {} repeats)\n",
          what, which, num.size, ratio[ratio.size() / 2], ratio.front(), ratio.back(),
          ratio.size());
    };
    for (const Entry& a : entries) {
      for (const Entry& b : entries) {
        if (a.size != b.size) continue;
        if (a.law == b.law && a.workload == BenchWorkload::polydisperse &&
            b.workload == BenchWorkload::monodisperse) {
          print_ratio(a, b, "polydisperse / monodisperse",
                      fmt::format("{} law", bench_law_name(a.law)));
        }
        if (a.workload == b.workload && a.law == BenchLaw::hertz_rolling &&
            b.law == BenchLaw::linear) {
          print_ratio(a, b, "hertz_rolling / linear", workload_name(a.workload));
        }
      }
    }
  }
  if (!o.json_file.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const BenchResult& r : results) out.push_back(to_json(r));
    std::ofstream f(o.json_file);
    f << out.dump(2) << "\n";
    if (!f) throw std::runtime_error(o.json_file + ": write failed");
  }
  return 0;
}

}  // namespace

Verb add_bench_verb(CLI::App& app, CommonOptions& common) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the engine on generated dense packings (or a scene) and report its costs");
  cmd->add_option("--sizes", options->sizes, "Ball counts of the generated packings")
      ->check(integer_in(10, 100000000));
  cmd->add_option("--steps", options->steps, "Timed steps per size")
      ->check(integer_in(1, std::int64_t{1} << 40));
  cmd->add_option("--seed", options->seed, "Seed of the generated packings");
  cmd->add_option("--law", options->law,
                  "Contact law of the generated packings' workload: linear, hertz_rolling "
                  "(Hertz-Mindlin with rolling resistance) or both (and their cost ratio)")
      ->check(CLI::IsMember({"linear", "hertz_rolling", "both"}));
  cmd->add_option("--repeats", options->repeats,
                  "Timed runs of each packing from the same start (the median run is shown, every "
                  "run's seconds are in the JSON)")
      ->check(integer_in(1, 1000));
  cmd->add_option("--json", options->json_file, "Also write the results to this JSON file");
  cmd->add_option("--scene", options->scene_file,
                  "Time this scene's balls, walls and material instead (its steps and output "
                  "settings are ignored)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--workload", options->workload,
                  "monodisperse (2 mm balls, the default), polydisperse (2 to 10 mm, graded by "
                  "mass evenly in log size) or both")
      ->check(CLI::IsMember({"monodisperse", "polydisperse", "both"}));
  cmd->add_option("--write-packing", options->packing_dir,
                  "Only write the generated packing (one size) to DIR/balls.csv and "
                  "DIR/geometry.txt");
  cmd->add_flag("--footprint", options->footprint,
                "Also print each run's arrays, bytes per ball each (what B/ball and step_B hold)");
  add_threads_option(cmd, common);
  return {cmd, [options] { return run_bench(*options); },
          "dssdem bench --sizes 1000 10000 --steps 500"};
}

}  // namespace cli
