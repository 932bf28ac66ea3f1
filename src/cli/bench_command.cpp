// `dssdem bench`: the engine's speed on a generated dense packing of a given size, so that users
// can see how the cost grows with the ball count (docs/PERFORMANCE.md).
//
// The workload is the one bench/compare-lammps runs against LAMMPS, at any size: 2 mm balls in a
// cylinder of height 2/7 of its diameter (the DSS specimen's shape), linear spring-dashpot with
// shear history, contact stiffness 5e5 N/m, friction 0.2, damping ratios 0.7 (normal) and 0.35
// (shear), frictionless walls, the top wall moving down at 5 mm/s, dt = 1e-6 s.
//
// The packing comes from a geometric relaxation, not from dynamics, so that it takes seconds:
// random centres at solid fraction 0.60 in the cylinder, then sweeps that push every overlapping
// pair (and ball-wall overlap) apart by half the overlap each, with momentum (each sweep also
// repeats 0.9 of the last one's displacement, which makes it converge in hundreds of sweeps rather
// than thousands), until no overlap exceeds 1e-3 of the diameter. The radius is then grown by
// 3e-4, so that the pairs that ended (almost) touching overlap by up to about 2 um and carry load,
// much as in the LAMMPS packing (86 kPa, mean coordination 5.5). Same size and seed give the same
// packing at any thread count (each sweep is a Jacobi update in a fixed order).
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "cli/scene_command.hpp"
#include "cli/verbs.hpp"
#include "dem/contacts.hpp"
#include "dem/diagnostics.hpp"
#include "dem/simulation.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "io/scene_config.hpp"

namespace cli {

namespace {

struct BenchOptions {
  std::vector<std::int64_t> sizes{1000, 10000, 100000};
  std::int64_t steps = 1000;
  std::uint64_t seed = 1;
  std::string json_file;
  std::string scene_file;
  std::string packing_dir;
};

constexpr double kBallRadius_m = 1.0e-3;
constexpr double kDensity_kg_m3 = 2670.0;
constexpr double kSolidFraction = 0.60;       // in the container, before the final growth
constexpr double kOverlapTolerance = 1.0e-3;  // of the diameter, to end the relaxation
constexpr double kMomentum = 0.9;             // share of the last sweep's displacement repeated
constexpr double kFinalGrowth = 3.0e-4;       // relative radius growth that loads the contacts
constexpr int kMaxSweeps = 5000;
constexpr double kTopWallSpeed_m_s = 0.005;

// splitmix64: a small, fully specified generator, so a seed means the same packing everywhere.
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

struct Packing {
  std::vector<dem::Vec3> centre_m;
  double radius_m = kBallRadius_m;
  double cylinder_radius_m = 0.0;  // axis along z through the origin
  double height_m = 0.0;           // between the plane z = 0 and the plane z = height_m
  int sweeps = 0;
  double max_overlap_m = 0.0;
};

// Cell grid over the container for the relaxation (cells one diameter wide).
struct RelaxGrid {
  double lo_x, lo_y, cell;
  int nx, ny, nz;
  std::vector<std::uint32_t> start, ball;

  int clampi(int v, int n) const { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
  std::uint32_t cell_of(const dem::Vec3& x) const {
    const int ix = clampi(static_cast<int>((x.x - lo_x) / cell), nx);
    const int iy = clampi(static_cast<int>((x.y - lo_y) / cell), ny);
    const int iz = clampi(static_cast<int>(x.z / cell), nz);
    return static_cast<std::uint32_t>((iz * ny + iy) * nx + ix);
  }
  void bin(const std::vector<dem::Vec3>& x) {
    start.assign(static_cast<std::size_t>(nx) * ny * nz + 1, 0);
    for (const dem::Vec3& p : x) ++start[cell_of(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    ball.resize(x.size());
    for (std::uint32_t i = 0; i < x.size(); ++i) ball[fill[cell_of(x[i])]++] = i;
  }
};

Packing generate_packing(std::int64_t n_balls, std::uint64_t seed) {
  Packing pk;
  const double r = kBallRadius_m;
  const double ball_volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double volume = static_cast<double>(n_balls) * ball_volume / kSolidFraction;
  // V = pi R^2 H with H = (2/7) 2R.
  pk.cylinder_radius_m = std::cbrt(7.0 * volume / (4.0 * std::numbers::pi));
  pk.height_m = 4.0 / 7.0 * pk.cylinder_radius_m;
  const double R = pk.cylinder_radius_m, H = pk.height_m;

  Random rng{seed};
  std::vector<dem::Vec3> x(static_cast<std::size_t>(n_balls));
  for (dem::Vec3& p : x) {
    const double rho = std::sqrt(rng.uniform()) * (R - r);
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    p = {rho * std::cos(phi), rho * std::sin(phi), r + rng.uniform() * (H - 2.0 * r)};
  }

  RelaxGrid g;
  g.cell = 2.0 * r;
  g.lo_x = g.lo_y = -R;
  g.nx = g.ny = static_cast<int>(2.0 * R / g.cell) + 1;
  g.nz = static_cast<int>(H / g.cell) + 1;
  std::vector<dem::Vec3> next(x.size()), previous(x);
  const std::int64_t n = n_balls;
  for (pk.sweeps = 0; pk.sweeps < kMaxSweeps; ++pk.sweeps) {
    g.bin(x);
    double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const dem::Vec3 xi = x[i];
      dem::Vec3 push;
      const std::uint32_t c = g.cell_of(xi);
      const int cx = static_cast<int>(c % g.nx), cy = static_cast<int>(c / g.nx % g.ny),
                cz = static_cast<int>(c / (static_cast<std::uint32_t>(g.nx) * g.ny));
      for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, g.nz - 1); ++z) {
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * g.ny + y) * g.nx;
          const std::uint32_t begin = g.start[row + std::max(cx - 1, 0)];
          const std::uint32_t end = g.start[row + std::min(cx + 1, g.nx - 1) + 1];
          for (std::uint32_t k = begin; k < end; ++k) {
            const std::uint32_t j = g.ball[k];
            if (j == i) continue;
            const dem::Vec3 d = x[j] - xi;
            const double d2 = dem::norm2(d);
            if (d2 >= 4.0 * r * r || d2 == 0.0) continue;
            const double dist = std::sqrt(d2);
            const double overlap = 2.0 * r - dist;
            worst = std::max(worst, overlap);
            push -= d * (0.5 * overlap / dist);
          }
        }
      }
      // The container: planes z = 0 and z = H, cylinder of radius R.
      if (xi.z < r) push.z += r - xi.z;
      if (xi.z > H - r) push.z -= xi.z - (H - r);
      const double rho = std::hypot(xi.x, xi.y);
      if (rho > R - r) {
        push.x -= xi.x / rho * (rho - (R - r));
        push.y -= xi.y / rho * (rho - (R - r));
      }
      next[i] = xi + push + (xi - previous[i]) * kMomentum;
    }
    previous.swap(x);
    x.swap(next);
    pk.max_overlap_m = worst;
    if (worst < kOverlapTolerance * 2.0 * r) break;
  }
  // Grow the balls slightly by shrinking the geometry (the radius stays 1 mm).
  const double s = 1.0 / (1.0 + kFinalGrowth);
  for (dem::Vec3& p : x) p *= s;
  pk.cylinder_radius_m *= s;
  pk.height_m *= s;
  pk.centre_m = std::move(x);
  return pk;
}

// The benchmark's materials and walls around a packing (contact stiffness 5e5 N/m: the ball and
// wall properties are 1e6 N/m, two in series).
dem::Simulation make_bench_simulation(const Packing& pk) {
  dem::Particles p;
  for (std::size_t i = 0; i < pk.centre_m.size(); ++i) {
    p.add(static_cast<std::int64_t>(i + 1), pk.centre_m[i], pk.radius_m, kDensity_kg_m3, 0);
  }
  const double k = 1.0e6;
  dem::Material m{kDensity_kg_m3, k, k, 0.2};
  dem::Damping d;
  d.normal_ratio = 0.7;
  d.shear_ratio = 0.35;
  std::vector<dem::Wall> walls(3);
  for (dem::Wall& w : walls) {
    w.normal_stiffness_N_per_m = w.shear_stiffness_N_per_m = k;
    w.friction = 0.0;
  }
  walls[0].name = "bottom";
  walls[0].shape = dem::PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {}};
  walls[1].name = "cylinder";
  dem::CylinderWall cyl;
  cyl.radius_m = pk.cylinder_radius_m;
  walls[1].shape = cyl;
  walls[2].name = "top";
  walls[2].shape =
      dem::PlaneWall{{0.0, 0.0, pk.height_m}, {0.0, 0.0, -1.0}, {0.0, 0.0, -kTopWallSpeed_m_s}};
  dem::SimulationSettings s;
  s.dt_s = 1.0e-6;
  return dem::Simulation(std::move(p), dem::MaterialTable({m}, d), std::move(walls), s);
}

struct BenchResult {
  std::string workload;
  std::size_t balls = 0;
  std::int64_t steps = 0;
  int threads = 1;
  double seconds = 0.0;
  double particle_steps_per_s = 0.0;
  double ns_per_ball_step = 0.0;
  double ns_per_contact = 0.0;   // per touching pair (ball-ball or ball-wall) per step
  double pairs_per_ball = 0.0;   // neighbour-list pairs (within the skin)
  double rebuild_share = 0.0;    // of the timed seconds
  std::size_t rebuilds = 0;
  double bytes_per_ball = 0.0;   // container capacities of balls, lists, history and scratch
  double peak_rss_bytes_per_ball = 0.0;
  double coordination = 0.0;     // mean contacts per ball, at the end
  double setup_s = 0.0;          // generation (or reading) of the packing
};

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

BenchResult time_simulation(dem::Simulation& sim, std::int64_t steps) {
  BenchResult r;
  r.balls = sim.particles().size();
  r.steps = steps;
  r.threads = omp_get_max_threads();
  sim.step();  // the first neighbour build and cold caches stay out of the figures
  const std::size_t rebuilds_before = sim.neighbors().rebuild_count();
  const dem::ContactCounts c0 = dem::contact_counts(sim);
  sim.set_profiling(true);
  sim.reset_profile();
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sim.set_profiling(false);
  const dem::ContactCounts c1 = dem::contact_counts(sim);
  const double contacts = 0.5 * static_cast<double>(c0.ball_ball + c0.ball_wall + c1.ball_ball +
                                                    c1.ball_wall);
  const double ball_steps = static_cast<double>(r.balls) * static_cast<double>(steps);
  r.particle_steps_per_s = ball_steps / r.seconds;
  r.ns_per_ball_step = 1e9 * r.seconds / ball_steps;
  r.ns_per_contact = contacts > 0.0 ? 1e9 * r.seconds / (contacts * static_cast<double>(steps)) : 0.0;
  r.pairs_per_ball = static_cast<double>(sim.neighbors().partner.size()) / static_cast<double>(r.balls);
  r.rebuild_share = sim.profile().rebuild_s / r.seconds;
  r.rebuilds = sim.neighbors().rebuild_count() - rebuilds_before;
  r.bytes_per_ball = static_cast<double>(sim.memory_bytes()) / static_cast<double>(r.balls);
  r.peak_rss_bytes_per_ball = peak_rss_bytes() / static_cast<double>(r.balls);
  r.coordination = c1.coordination();
  return r;
}

void write_packing(const Packing& pk, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string balls = dir + "/balls.csv";
  std::unique_ptr<std::FILE, io::FileCloser> f(io::open_for_writing(balls));
  fmt::print(f.get(), "id,x_m,y_m,z_m,radius_m\n");
  for (std::size_t i = 0; i < pk.centre_m.size(); ++i) {
    const dem::Vec3& x = pk.centre_m[i];
    fmt::print(f.get(), "{},{:.17g},{:.17g},{:.17g},{:.17g}\n", i + 1, x.x, x.y, x.z, pk.radius_m);
  }
  if (std::ferror(f.get())) throw std::runtime_error(balls + ": write failed (disk full?)");
  const std::string geometry = dir + "/geometry.txt";
  std::unique_ptr<std::FILE, io::FileCloser> g(io::open_for_writing(geometry));
  fmt::print(g.get(),
             "# the container of balls.csv: planes z = 0 and z = height_m, cylinder about z\n"
             "balls {}\nradius_m {:.17g}\ncylinder_radius_m {:.17g}\nheight_m {:.17g}\n",
             pk.centre_m.size(), pk.radius_m, pk.cylinder_radius_m, pk.height_m);
  if (std::ferror(g.get())) throw std::runtime_error(geometry + ": write failed (disk full?)");
}

void print_header() {
  fmt::print("{:>9} {:>6} {:>3} {:>10} {:>9} {:>8} {:>6} {:>8} {:>4} {:>7} {:>7} {:>5} {:>7}\n",
             "balls", "steps", "thr", "p-steps/s", "ns/ball", "ns/cont", "pairs", "rebuild", "reb",
             "B/ball", "RSS/b", "Z", "setup_s");
}

void print_row(const BenchResult& r) {
  fmt::print("{:>9} {:>6} {:>3} {:>10.3e} {:>9.1f} {:>8.2f} {:>6.2f} {:>7.1f}% {:>4} {:>7.0f} {:>7.0f} "
             "{:>5.2f} {:>7.1f}\n",
             r.balls, r.steps, r.threads, r.particle_steps_per_s, r.ns_per_ball_step,
             r.ns_per_contact, r.pairs_per_ball, 100.0 * r.rebuild_share, r.rebuilds,
             r.bytes_per_ball, r.peak_rss_bytes_per_ball, r.coordination, r.setup_s);
  std::fflush(stdout);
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
          {"peak_rss_bytes_per_ball", r.peak_rss_bytes_per_ball},
          {"coordination", r.coordination},
          {"setup_seconds", r.setup_s}};
}

int run_bench(const BenchOptions& o) {
  if (!o.packing_dir.empty()) {
    if (o.sizes.size() != 1) {
      throw io::InputError("--write-packing: found " + std::to_string(o.sizes.size()) +
                           " sizes, expected exactly one (--sizes N)");
    }
    const Packing pk = generate_packing(o.sizes[0], o.seed);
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
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    BenchResult r = time_simulation(sim, o.steps);
    r.workload = o.scene_file;
    r.setup_s = setup;
    print_row(r);
    results.push_back(r);
  } else {
    for (std::int64_t n : o.sizes) {
      const auto t0 = std::chrono::steady_clock::now();
      const Packing pk = generate_packing(n, o.seed);
      dem::Simulation sim = make_bench_simulation(pk);
      const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      BenchResult r = time_simulation(sim, o.steps);
      r.workload = "cylinder";
      r.setup_s = setup;
      print_row(r);
      results.push_back(r);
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
      ->check(CLI::Range(std::int64_t{10}, std::int64_t{100000000}));
  cmd->add_option("--steps", options->steps, "Timed steps per size")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  cmd->add_option("--seed", options->seed, "Seed of the generated packings");
  cmd->add_option("--json", options->json_file, "Also write the results to this JSON file");
  cmd->add_option("--scene", options->scene_file,
                  "Time this scene's balls, walls and material instead (its steps and output "
                  "settings are ignored)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--write-packing", options->packing_dir,
                  "Only write the generated packing (one size) to DIR/balls.csv and "
                  "DIR/geometry.txt");
  add_threads_option(cmd, common);
  return {cmd, [options] { return run_bench(*options); }};
}

}  // namespace cli
