#include "run_fixture.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dss/sample.hpp"
#include "results/force_chains.hpp"

namespace test_fixture {

namespace {

std::ofstream open(const std::filesystem::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  return f;
}

// Smooth made-up curves with the shapes the paper describes: hardening stress ratio, contraction,
// k rising from 0.7 toward 0.9.
double ratio_at(double g) {
  return 0.5 * (1.0 - std::exp(-g / 0.8));
}
double eps_v_at(double g) {
  return 0.9 * (1.0 - std::exp(-g / 2.5));
}
double k_wall_at(double g) {
  return 0.7 + 0.2 * (1.0 - std::exp(-g / 3.0));
}

void write_chains(const std::filesystem::path& file, double gamma_pct) {
  std::ofstream f = open(file);
  f << results::kForceChainHeader << "\n";
  const double major = synthetic_chain_direction_deg(gamma_pct) * std::numbers::pi / 180.0;
  const double s = 2.0e-3;  // lattice spacing, m
  // The y = 0 plane links of a lattice: along x, along z and both diagonals of x-z, plus one
  // off-plane layer (y = +-4 mm) that the slab must leave out.
  const int offsets[4][2] = {{1, 0}, {0, 1}, {1, 1}, {-1, 1}};
  unsigned seed = 12345u;
  for (int layer : {-2, 0, 2}) {
    for (int i = -10; i <= 10; ++i) {
      for (int k = -5; k <= 5; ++k) {
        for (const auto& o : offsets) {
          const int i2 = i + o[0], k2 = k + o[1];
          if (i2 < -10 || i2 > 10 || k2 > 5) continue;
          const double x1 = i * s, z1 = k * s, x2 = i2 * s, z2 = k2 * s, y = layer * s;
          const double theta = std::atan2(z2 - z1, x2 - x1);
          seed = seed * 1664525u + 1013904223u;  // a fixed LCG: the same file every time
          const double noise = 0.85 + 0.3 * (seed >> 8) / double(1u << 24);
          const double c = std::cos(theta - major);
          const double fn = 20.0 * (0.2 + 2.0 * std::pow(c * c, 4)) * noise;
          fmt::print(
              f, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n",
              x1, y, z1, x2, y, z2, 0.5 * (x1 + x2), y, 0.5 * (z1 + z2), fn, 0.2 * fn);
        }
      }
    }
  }
}

}  // namespace

double synthetic_stress_ratio(double gamma_pct) {
  return ratio_at(gamma_pct);
}

double synthetic_sigma1_angle_deg(double gamma_pct) {
  return 45.0 * (1.0 - std::exp(-gamma_pct / 1.5));
}

double synthetic_chain_direction_deg(double gamma_pct) {
  return 90.0 + 45.0 * (1.0 - std::exp(-gamma_pct / 3.0));
}

void write_synthetic_run(const std::string& dir, const SyntheticRun& spec) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  fs::create_directories(root / "forcechains");
  {
    std::ofstream f = open(root / "history.csv");
    // Written as a run writes it (dss/sample.hpp's schema), from SI values.
    f << dss::history_header();
    dss::Sample row;
    long step = 0;
    row.stage = dss::Stage::generate;
    for (int i = 0; i < 3; ++i, step += 1000) {
      row.step = step;
      row.time_s = step * 1e-6;
      row.void_ratio = 0.9;
      row.coordination = 2.0 + i;
      row.unbalanced_ratio = 0.5;
      row.kinetic_energy_J = 1e-3;
      f << dss::history_row(row);
    }
    row.stage = dss::Stage::consolidate;
    for (int i = 1; i <= 5; ++i, step += 1000) {
      row.step = step;
      row.time_s = step * 1e-6;
      row.tau_xz_Pa = 100.0;
      row.sigma_zz_Pa = 1e3 * spec.sigma_zz_kPa * i / 5.0;
      row.stress_ratio = 0.001;
      row.eps_v = 5e-4 * i;
      row.void_ratio = 0.62;
      row.k_ms = 0.7;
      row.k_wall = 0.72;
      row.coordination = 5.2;
      row.unbalanced_ratio = 1e-2;
      row.kinetic_energy_J = 1e-4;
      f << dss::history_row(row);
    }
    row.stage = dss::Stage::shear;
    for (int i = 0; i < spec.shear_rows; ++i, step += 100) {
      const double g = spec.gamma_max_pct * i / (spec.shear_rows - 1);
      const double ratio = spec.response_scale * ratio_at(g), k = k_wall_at(g);
      row.step = step;
      row.time_s = step * 1e-6;
      row.gamma = g / 100.0;
      row.tau_xz_Pa = 1e3 * ratio * spec.sigma_zz_kPa;
      row.sigma_zz_Pa = 1e3 * spec.sigma_zz_kPa;
      row.stress_ratio = ratio;
      row.eps_v = spec.response_scale * eps_v_at(g) / 100.0;
      row.void_ratio = 0.614 - 0.01 * eps_v_at(g);
      row.k_ms = k - 0.03;
      row.k_wall = k;
      row.sigma1_angle_rad = synthetic_sigma1_angle_deg(g) * std::numbers::pi / 180.0;
      row.fabric_angle_rad = (synthetic_chain_direction_deg(g) - 90.0) * std::numbers::pi / 180.0;
      row.coordination = 5.4;
      row.unbalanced_ratio = 2e-3;
      row.kinetic_energy_J = 1e-5;
      f << dss::history_row(row);
    }
  }
  if (!spec.angle_columns) {
    // The two direction columns are the schema's last: cut them off every line.
    std::ifstream in(root / "history.csv");
    std::string text, line;
    while (std::getline(in, line)) {
      for (int k = 0; k < 2; ++k) line.erase(line.rfind(','));
      text += line + "\n";
    }
    in.close();
    open(root / "history.csv") << text;
  }
  if (spec.write_summary) {
    std::ofstream f = open(root / "summary.json");
    fmt::print(f, R"({{
  "case_id": "{}", "n_balls": 10000, "e_c": 0.6180, "e_c_global": 0.6320,
  "sigma_zz_c_kPa": {:.1f}, "k0": 0.700, "k0_wall": 0.720,
  "peak_stress_ratio": {:.4f}, "gamma_at_peak_pct": 10.0,
  "stress_ratio_at_5pct": {:.4f}, "eps_v_at_5pct": {:.4f}, "k_at_5pct": {:.4f},
  "steps_total": 123456, "wall_seconds": 12.5, "particle_steps_per_second": 9.9e7,
  "threads": 2, "version": "synthetic-fixture"
}}
)",
               spec.case_id, spec.sigma_zz_kPa, ratio_at(10.0), ratio_at(5.0), eps_v_at(5.0),
               k_wall_at(5.0));
  }
  {
    std::ofstream f = open(root / "case.toml");
    fmt::print(
        f,
        "# synthetic fixture, not a real case\nid = \"{}\"\n[contact]\nstiffness_N_per_m = {:g}\n"
        "friction = {:g}\nshear_damping_ratio = 0\n[consolidation]\nsigma_zz_kPa = {:g}\n",
        spec.case_id, spec.stiffness_N_per_m, spec.friction, spec.sigma_zz_kPa);
  }
  for (double g : spec.chain_strains_pct)
    write_chains(root / "forcechains" / results::force_chain_file_name(g), g);
}

}  // namespace test_fixture
