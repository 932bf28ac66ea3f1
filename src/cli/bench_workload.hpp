// The workload of `dssdem bench`: the engine around a generated dense packing
// (dem/dense_packing.hpp) or a scene, timed for a number of steps, and the packing written for
// bench/compare-lammps, which runs the same workload in LAMMPS (docs/PERFORMANCE.md).
//
// The workload: 2 mm balls (or, polydisperse, 2 to 10 mm) in a cylinder of height 2/7 of its
// diameter (the DSS specimen's shape), linear spring-dashpot with shear history, contact stiffness
// 5e5 N/m, friction 0.2, damping ratios 0.7 (normal) and 0.35 (shear), frictionless walls, the top
// wall moving down at 5 mm/s, dt = 1e-6 s. Its Hertz-Mindlin form (BenchLaw::hertz_rolling) has the
// same balls, walls and step with Hertz-Mindlin contacts and rolling resistance: E = 5 GPa, nu =
// 0.25 (at the packing's median overlap, 1.4 % of R*, a contact stiffness of 3.1e5 N/m; at its
// largest, 9 %, 8e5 N/m), restitution 0.2, friction 0.2, rolling friction 0.1 between the balls (no
// rolling dashpot, as LIGGGHTS's epsd2); the walls of the balls' material, frictionless and not
// resisting rolling (bench/compare-lammps --law hertz_rolling runs the same in LAMMPS).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/dense_packing.hpp"
#include "dem/simulation.hpp"

namespace cli {

constexpr double kBenchBallRadius_m = 1.0e-3;

// The polydisperse workload: the same container, law and steps, with balls of 2 to 10 mm (a size
// ratio of 5) graded by mass evenly in log size (a straight line on a lab's grading chart, Cu
// 2.24), drawn by number (dss/grading.hpp) for the periodic block of the packing; the neighbour
// skin a tenth of the smallest diameter, as in a graded DSS run.
constexpr double kPolyMinDiameter_m = 2.0e-3, kPolyMaxDiameter_m = 10.0e-3;
// The size factors (diameter / 2 mm) of the packing's periodic block.
std::vector<double> polydisperse_block_factors(std::uint64_t seed);

// The two workloads of `dssdem bench`.
enum class BenchWorkload { monodisperse, polydisperse };
const char* workload_name(BenchWorkload w);  // "cylinder", "cylinder-polydisperse"
dem::DensePacking bench_packing(BenchWorkload w, std::int64_t n_balls, std::uint64_t seed);
// The balls' volume over the container's.
double solid_fraction(const dem::DensePacking& pk);

// What one timed run cost.
struct BenchResult {
  std::string workload;
  std::size_t balls = 0;
  std::int64_t steps = 0;
  int threads = 1;
  double seconds = 0.0;
  double particle_steps_per_s = 0.0;
  double ns_per_ball_step = 0.0;
  double ns_per_contact = 0.0;  // per touching pair (ball-ball or ball-wall) per step
  double pairs_per_ball = 0.0;  // neighbour-list pairs (within the skin)
  double rebuild_share = 0.0;   // of the timed seconds
  std::size_t rebuilds = 0;
  double bytes_per_ball = 0.0;       // container capacities of balls, lists, history and scratch
  double step_bytes_per_ball = 0.0;  // of those, the arrays a step touches
  std::vector<dem::MemoryItem> footprint;  // array by array, at the end of the run
  double peak_rss_bytes_per_ball = 0.0;
  double coordination = 0.0;           // mean contacts per ball, at the end
  double setup_s = 0.0;                // generation (or reading) of the packing
  double solid_fraction = 0.0;         // of a generated packing
  std::vector<double> repeat_seconds;  // every repeat's timed seconds (--repeats)
};

// The contact law of the benchmark's workload.
enum class BenchLaw { linear, hertz_rolling };
inline const char* bench_law_name(BenchLaw law) {
  return law == BenchLaw::linear ? "linear" : "hertz_rolling";
}

// The benchmark's materials and walls around a packing.
dem::Simulation make_bench_simulation(const dem::DensePacking& pk, BenchLaw law = BenchLaw::linear);

// Times `steps` steps of `sim` after one untimed step (the first neighbour build and cold caches
// stay out of the figures).
BenchResult time_simulation(dem::Simulation& sim, std::int64_t steps);

// Writes DIR/balls.csv (the ball CSV format) and DIR/geometry.txt (the container).
void write_packing(const dem::DensePacking& pk, const std::string& dir);

}  // namespace cli
