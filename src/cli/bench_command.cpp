// `dssdem bench`: the engine's speed on a generated dense packing of a given size, so that users
// can see how the cost grows with the ball count (docs/PERFORMANCE.md).
//
// The workload is the one bench/compare-lammps runs against LAMMPS, at any size: 2 mm balls in a
// cylinder of height 2/7 of its diameter (the DSS specimen's shape), linear spring-dashpot with
// shear history, contact stiffness 5e5 N/m, friction 0.2, damping ratios 0.7 (normal) and 0.35
// (shear), frictionless walls, the top wall moving down at 5 mm/s, dt = 1e-6 s.
//
// The packing is built, not simulated, so that 10^6 balls take seconds: a periodic cube of 3,000
// balls is jammed once by a geometric relaxation, copies of it fill the cylinder (periodic, so
// they fit together without overlap), the balls whose centres lie in the cylinder are kept, and
// a last relaxation inside the walls pushes the cut layer (which sticks out) in, packing it as
// densely as the inside. A relaxation sweep pushes every overlapping pair apart by half the
// overlap each, with momentum (each sweep also repeats 0.9 of the last one's displacement, which
// makes it converge in hundreds of sweeps rather than thousands). The cube starts from random
// centres at solid fraction 0.55 and its balls grow by steps, a step that no longer relaxes being
// undone and halved (the packing has jammed), so that it ends just below jamming, nearly every
// ball touching its neighbours; the radius then grows by 3e-4, so that those pairs overlap by
// about 0.6 um and carry load, much as in the LAMMPS packing (86 kPa, mean coordination 5.5).
// Same size and seed give the same packing at any thread count (each sweep is a Jacobi update
// in a fixed order).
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
constexpr int kBlockBalls = 3000;             // balls of the periodic cube
constexpr double kStartSolidFraction = 0.55;  // of the random start
constexpr double kOverlapTolerance = 1.0e-3;  // of the diameter, for a relaxation to be done
constexpr double kMomentum = 0.9;             // share of the last sweep's displacement repeated
constexpr int kRelaxSweeps = 250;             // at most, per relaxation
constexpr double kFinalGrowth = 3.0e-4;       // relative radius growth that loads the contacts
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
  int sweeps = 0;                  // relaxation sweeps of the periodic cube
};

// The periodic cube of side L (balls of radius r), binned in cells at least a diameter wide.
struct PeriodicGrid {
  double side = 0.0;
  int cells = 1;  // per edge
  std::vector<std::uint32_t> start, ball;

  int cell_index(double c) const {
    const int k = static_cast<int>(c / side * cells);
    return k < 0 ? 0 : (k >= cells ? cells - 1 : k);
  }
  std::uint32_t cell_of(const dem::Vec3& x) const {
    return static_cast<std::uint32_t>((cell_index(x.z) * cells + cell_index(x.y)) * cells +
                                      cell_index(x.x));
  }
  void bin(const std::vector<dem::Vec3>& x) {
    start.assign(static_cast<std::size_t>(cells) * cells * cells + 1, 0);
    for (const dem::Vec3& p : x) ++start[cell_of(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    ball.resize(x.size());
    for (std::uint32_t i = 0; i < x.size(); ++i) ball[fill[cell_of(x[i])]++] = i;
  }
};

double wrap(double c, double side) {
  return c - side * std::floor(c / side);
}

// Relaxes the periodic packing x (radius r, cube side L) by at most kRelaxSweeps sweeps; true
// when it got to no overlap above the tolerance and no more motion; counts the sweeps.
bool relax_periodic(std::vector<dem::Vec3>& x, double r, double L, int& sweeps) {
  PeriodicGrid g;
  g.side = L;
  g.cells = std::max(1, static_cast<int>(L / (2.0 * r)));
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  std::vector<dem::Vec3> next(x.size()), previous(x);
  const double tolerance = kOverlapTolerance * 2.0 * r;
  for (int s = 0; s < kRelaxSweeps; ++s, ++sweeps) {
    g.bin(x);
    double worst = 0.0, moved = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst, moved)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const dem::Vec3 xi = x[i];
      dem::Vec3 push;
      const int cx = g.cell_index(xi.x), cy = g.cell_index(xi.y), cz = g.cell_index(xi.z);
      // The 27 neighbour cells, each once even when the cube is only a few cells wide.
      const int span = std::min(g.cells, 3);
      for (int dz = 0; dz < span; ++dz) {
        for (int dy = 0; dy < span; ++dy) {
          for (int dx = 0; dx < span; ++dx) {
            const int zc = (cz + dz - 1 + g.cells) % g.cells,
                      yc = (cy + dy - 1 + g.cells) % g.cells,
                      xc = (cx + dx - 1 + g.cells) % g.cells;
            const std::size_t c = (static_cast<std::size_t>(zc) * g.cells + yc) * g.cells + xc;
            for (std::uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
              const std::uint32_t j = g.ball[k];
              if (j == i) continue;
              dem::Vec3 d = x[j] - xi;  // minimum image
              d.x -= L * std::round(d.x / L);
              d.y -= L * std::round(d.y / L);
              d.z -= L * std::round(d.z / L);
              const double d2 = dem::norm2(d);
              if (d2 >= 4.0 * r * r || d2 == 0.0) continue;
              const double dist = std::sqrt(d2);
              const double overlap = 2.0 * r - dist;
              worst = std::max(worst, overlap);
              push -= d * (0.5 * overlap / dist);
            }
          }
        }
      }
      const dem::Vec3 step = push + (xi - previous[i]) * kMomentum;
      next[i] = {wrap(xi.x + step.x, L), wrap(xi.y + step.y, L), wrap(xi.z + step.z, L)};
      moved = std::max(moved, dem::norm2(step));
    }
    // The momentum term needs the previous positions unwrapped relative to the new ones.
    for (std::size_t i = 0; i < x.size(); ++i) {
      dem::Vec3 back = x[i] - next[i];
      back.x -= L * std::round(back.x / L);
      back.y -= L * std::round(back.y / L);
      back.z -= L * std::round(back.z / L);
      previous[i] = next[i] + back;
    }
    x.swap(next);
    if (worst < tolerance && moved < 0.01 * tolerance * tolerance) return true;
  }
  return false;
}

// A jammed periodic cube of kBlockBalls balls of radius 1 (its side returned in `side`).
std::vector<dem::Vec3> jammed_block(std::uint64_t seed, double& side, int& sweeps) {
  const double ball_volume = 4.0 / 3.0 * std::numbers::pi;
  side = std::cbrt(kBlockBalls * ball_volume / kStartSolidFraction);
  Random rng{seed};
  std::vector<dem::Vec3> x(kBlockBalls);
  for (dem::Vec3& p : x) p = {rng.uniform() * side, rng.uniform() * side, rng.uniform() * side};
  double r = 1.0;
  relax_periodic(x, r, side, sweeps);
  // Grow by steps (as a radius factor); a step that does not relax is undone and halved.
  double step = 0.02;
  while (step > 2.0e-4) {
    std::vector<dem::Vec3> trial = x;
    if (relax_periodic(trial, r * (1.0 + step), side, sweeps)) {
      x.swap(trial);
      r *= 1.0 + step;
    } else {
      step *= 0.5;
    }
  }
  // Back to radius 1, grown by kFinalGrowth (the cube shrinks instead of the balls growing).
  const double s = 1.0 / (r * (1.0 + kFinalGrowth));
  for (dem::Vec3& p : x) p *= s;
  side *= s;
  return x;
}

// Relaxes x (radius r) inside the cylinder of radius R between the planes z = 0 and z = H, the
// walls pushing balls back in, for `count` sweeps; returns the largest overlap left.
double relax_in_cylinder(std::vector<dem::Vec3>& x, double r, double R, double H, int count) {
  const double cell = 2.0 * r;
  const int nxy = static_cast<int>(2.0 * R / cell) + 1, nz = static_cast<int>(H / cell) + 1;
  const auto index = [&](double c, double lo, int n) {
    const int k = static_cast<int>((c - lo) / cell);
    return k < 0 ? 0 : (k >= n ? n - 1 : k);
  };
  const auto cell_of = [&](const dem::Vec3& p) {
    return static_cast<std::uint32_t>((index(p.z, 0.0, nz) * nxy + index(p.y, -R, nxy)) * nxy +
                                      index(p.x, -R, nxy));
  };
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  std::vector<dem::Vec3> next(x.size()), previous(x);
  std::vector<std::uint32_t> start, ball(x.size());
  double worst = 0.0;
  for (int s = 0; s < count; ++s) {
    start.assign(static_cast<std::size_t>(nxy) * nxy * nz + 1, 0);
    for (const dem::Vec3& p : x) ++start[cell_of(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::uint32_t i = 0; i < x.size(); ++i) ball[fill[cell_of(x[i])]++] = i;
    }
    worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const dem::Vec3 xi = x[i];
      dem::Vec3 push;
      const int cx = index(xi.x, -R, nxy), cy = index(xi.y, -R, nxy), cz = index(xi.z, 0.0, nz);
      for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z) {
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, nxy - 1); ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * nxy + y) * nxy;
          for (std::uint32_t k = start[row + std::max(cx - 1, 0)];
               k < start[row + std::min(cx + 1, nxy - 1) + 1]; ++k) {
            const std::uint32_t j = ball[k];
            if (j == i) continue;
            const dem::Vec3 d = x[j] - xi;
            const double d2 = dem::norm2(d);
            if (d2 >= 4.0 * r * r || d2 == 0.0) continue;
            const double dist = std::sqrt(d2);
            worst = std::max(worst, 2.0 * r - dist);
            push -= d * (0.5 * (2.0 * r - dist) / dist);
          }
        }
      }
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
  }
  return worst;
}

Packing generate_packing(std::int64_t n_balls, std::uint64_t seed) {
  Packing pk;
  double side = 0.0;
  const std::vector<dem::Vec3> block = jammed_block(seed, side, pk.sweeps);
  const double r = 1.0;  // radius in the block's units
  // The cylinder (height 2/7 of its diameter) holding about n_balls at the block's density.
  const double density = static_cast<double>(kBlockBalls) / (side * side * side);
  const double R =
      std::cbrt(7.0 * static_cast<double>(n_balls) / density / (4.0 * std::numbers::pi));
  const double H = 4.0 / 7.0 * R;
  const int tiles_xy = static_cast<int>(std::ceil(R / side)),
            tiles_z = static_cast<int>(std::ceil(H / side));
  // Copies of the block, cut to the cylinder by the centres: the balls at the cut stick out of
  // the walls, and the relaxation below pushes them in, which packs the cut layer as densely as
  // the inside (walls tangent to the balls left the cut layer loose, and it unloaded at once).
  std::vector<dem::Vec3> x;
  for (int tz = 0; tz < tiles_z; ++tz) {
    for (int ty = -tiles_xy; ty < tiles_xy; ++ty) {
      for (int tx = -tiles_xy; tx < tiles_xy; ++tx) {
        for (const dem::Vec3& b : block) {
          const dem::Vec3 c = b + dem::Vec3{tx * side, ty * side, tz * side};
          if (std::hypot(c.x, c.y) < R && c.z < H) x.push_back(c);
        }
      }
    }
  }
  relax_in_cylinder(x, r, R, H, kRelaxSweeps);
  const double scale = kBallRadius_m / r;
  for (dem::Vec3& c : x) c *= scale;
  pk.cylinder_radius_m = R * scale;
  pk.height_m = H * scale;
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
  double ns_per_contact = 0.0;  // per touching pair (ball-ball or ball-wall) per step
  double pairs_per_ball = 0.0;  // neighbour-list pairs (within the skin)
  double rebuild_share = 0.0;   // of the timed seconds
  std::size_t rebuilds = 0;
  double bytes_per_ball = 0.0;  // container capacities of balls, lists, history and scratch
  double peak_rss_bytes_per_ball = 0.0;
  double coordination = 0.0;  // mean contacts per ball, at the end
  double setup_s = 0.0;       // generation (or reading) of the packing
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
  const double contacts =
      0.5 * static_cast<double>(c0.ball_ball + c0.ball_wall + c1.ball_ball + c1.ball_wall);
  const double ball_steps = static_cast<double>(r.balls) * static_cast<double>(steps);
  r.particle_steps_per_s = ball_steps / r.seconds;
  r.ns_per_ball_step = 1e9 * r.seconds / ball_steps;
  r.ns_per_contact =
      contacts > 0.0 ? 1e9 * r.seconds / (contacts * static_cast<double>(steps)) : 0.0;
  r.pairs_per_ball =
      static_cast<double>(sim.neighbors().partner.size()) / static_cast<double>(r.balls);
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
  fmt::print(
      "{:>9} {:>6} {:>3} {:>10.3e} {:>9.1f} {:>8.2f} {:>6.2f} {:>7.1f}% {:>4} {:>7.0f} {:>7.0f} "
      "{:>5.2f} {:>7.1f}\n",
      r.balls, r.steps, r.threads, r.particle_steps_per_s, r.ns_per_ball_step, r.ns_per_contact,
      r.pairs_per_ball, 100.0 * r.rebuild_share, r.rebuilds, r.bytes_per_ball,
      r.peak_rss_bytes_per_ball, r.coordination, r.setup_s);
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
    const double setup =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
      const double setup =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
