#include "cli/bench_workload.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "dem/contacts.hpp"
#include "dem/diagnostics.hpp"
#include "dss/grading.hpp"
#include "io/ball_csv_writer.hpp"
#include "io/output_dir.hpp"

namespace cli {

namespace {

constexpr double kDensity_kg_m3 = 2670.0;
constexpr double kTopWallSpeed_m_s = 0.005;

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

}  // namespace

// Contact stiffness 5e5 N/m: the ball and wall properties are 1e6 N/m, two in series.
dem::Simulation make_bench_simulation(const dem::DensePacking& pk, BenchLaw law) {
  dem::Particles p;
  double r_min = pk.radius_m;
  for (std::size_t i = 0; i < pk.centre_m.size(); ++i) {
    const double r = dem::packing_radius_m(pk, i);
    r_min = std::min(r_min, r);
    p.add(static_cast<std::int64_t>(i + 1), pk.centre_m[i], r, kDensity_kg_m3, 0);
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
  // Mixed sizes: a tenth of the smallest diameter (dss::neighbour_skin_m); one size: the engine's
  // default, a tenth of the diameter.
  if (!pk.radii_m.empty()) s.skin_m = 0.1 * 2.0 * r_min;
  if (law == BenchLaw::hertz_rolling) {
    m.youngs_modulus_Pa = 5.0e9;
    m.poisson_ratio = 0.25;
    m.restitution = 0.2;
    m.rolling_friction = 0.1;
    for (dem::Wall& w : walls) {  // of the balls' material, frictionless, not resisting rolling
      w.youngs_modulus_Pa = m.youngs_modulus_Pa;
      w.poisson_ratio = m.poisson_ratio;
      w.restitution = m.restitution;
    }
    const dem::LawDetails hertz{dem::CoulombNormal::spring, dem::ShearRotation::keep_length,
                                dem::ContactModel::hertz_mindlin};
    return dem::Simulation(std::move(p), dem::MaterialTable({m}, dem::Damping{}, hertz),
                           std::move(walls), s);
  }
  return dem::Simulation(std::move(p), dem::MaterialTable({m}, d), std::move(walls), s);
}

BenchResult time_simulation(dem::Simulation& sim, std::int64_t steps) {
  BenchResult r;
  r.balls = sim.particles().size();
  r.steps = steps;
  r.threads = omp_get_max_threads();
  sim.step();
  const std::size_t rebuilds_before = sim.neighbors().rebuild_count();
  const dem::ContactCounts c0 = dem::contact_counts(sim);
  sim.set_profiling(true);
  sim.reset_profile();
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The footprint as the steps left it (reading the list below brings the histories back into it).
  r.footprint = sim.memory_items();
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
  r.bytes_per_ball =
      static_cast<double>(dem::memory_total(r.footprint)) / static_cast<double>(r.balls);
  r.step_bytes_per_ball =
      static_cast<double>(dem::memory_total(r.footprint, true)) / static_cast<double>(r.balls);
  r.peak_rss_bytes_per_ball = peak_rss_bytes() / static_cast<double>(r.balls);
  r.coordination = c1.coordination();
  return r;
}

std::vector<double> polydisperse_block_factors(std::uint64_t seed) {
  dss::SpecimenSpec s;
  s.grading.form = dss::SizeForm::gradation_file;
  s.grading.points = {{kPolyMinDiameter_m, 0.0}, {kPolyMaxDiameter_m, 1.0}};
  s.n_balls = dem::kDensePackingBlockBalls;
  s.seed = seed;
  std::vector<double> f = dss::draw_diameters(s);
  for (double& d : f) d /= 2.0 * kBenchBallRadius_m;
  return f;
}

const char* workload_name(BenchWorkload w) {
  return w == BenchWorkload::polydisperse ? "cylinder-polydisperse" : "cylinder";
}

dem::DensePacking bench_packing(BenchWorkload w, std::int64_t n_balls, std::uint64_t seed) {
  if (w == BenchWorkload::monodisperse) {
    return dem::dense_cylinder_packing(n_balls, seed, kBenchBallRadius_m);
  }
  return dem::dense_cylinder_packing(n_balls, seed, kBenchBallRadius_m,
                                     polydisperse_block_factors(seed));
}

double solid_fraction(const dem::DensePacking& pk) {
  double v = 0.0;
  for (std::size_t i = 0; i < pk.centre_m.size(); ++i)
    v += std::pow(dem::packing_radius_m(pk, i), 3);
  v *= 4.0 / 3.0 * std::numbers::pi;
  return v / (std::numbers::pi * pk.cylinder_radius_m * pk.cylinder_radius_m * pk.height_m);
}

void write_packing(const dem::DensePacking& pk, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<io::BallRecord> balls(pk.centre_m.size());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    balls[i] = {static_cast<std::int64_t>(i + 1), pk.centre_m[i], dem::packing_radius_m(pk, i), {}};
  }
  io::write_ball_csv(dir + "/balls.csv", balls, false);
  const std::string geometry = dir + "/geometry.txt";
  std::unique_ptr<std::FILE, io::FileCloser> g(io::open_for_writing(geometry));
  fmt::print(g.get(),
             "# the container of balls.csv: planes z = 0 and z = height_m, cylinder about z\n"
             "balls {}\nradius_m {:.17g}\ncylinder_radius_m {:.17g}\nheight_m {:.17g}\n",
             pk.centre_m.size(), pk.radius_m, pk.cylinder_radius_m, pk.height_m);
  io::check_written(g.get(), geometry);
}

}  // namespace cli
