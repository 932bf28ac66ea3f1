#include "dss/specimen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "dss/feasibility.hpp"
#include "dss/spec_error.hpp"

namespace dss {

namespace {
// Uniform in [0, 1) from the top 53 bits: the same numbers from every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
}  // namespace

dem::Particles place_balls(const CaseSpec& spec) {
  const SpecimenSpec& s = spec.specimen;
  const double r0 = 0.5 * s.ball_diameter_m / radius_multiplier(spec);
  const double R = 0.5 * s.diameter_m - r0;  // range of the centres
  const double Z = 0.5 * s.height_m - r0;
  if (R <= 0.0 || Z <= 0.0) {
    throw SpecError(
        "specimen", "",
        fmt::format("a ball of {} mm does not fit the specimen", s.ball_diameter_m * 1e3));
  }
  // Grid of cells one placement diameter wide; each cell keeps a chain of its balls.
  const double cell = 2.0 * r0;
  const int nxy = static_cast<int>(std::ceil(2.0 * R / cell)) + 1;
  const int nz = static_cast<int>(std::ceil(2.0 * Z / cell)) + 1;
  std::vector<std::int32_t> head(static_cast<std::size_t>(nxy) * nxy * nz, -1);
  std::vector<std::int32_t> next;
  std::vector<dem::Vec3> centres;
  centres.reserve(s.n_balls);
  auto cell_of = [&](double v, double lo, int n) {
    const int c = static_cast<int>((v - lo) / cell);
    return c < 0 ? 0 : (c >= n ? n - 1 : c);
  };

  std::mt19937_64 rng(s.seed);
  const int max_attempts = 20000;
  for (std::int64_t i = 0; i < s.n_balls; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      // Uniform in the disc (area-preserving radius) and in z.
      const double rho = R * std::sqrt(uniform01(rng));
      const double phi = 2.0 * M_PI * uniform01(rng);
      const dem::Vec3 x{rho * std::cos(phi), rho * std::sin(phi), Z * (2.0 * uniform01(rng) - 1.0)};
      const int cx = cell_of(x.x, -R, nxy), cy = cell_of(x.y, -R, nxy), cz = cell_of(x.z, -Z, nz);
      bool free = true;
      for (int z = std::max(cz - 1, 0); free && z <= std::min(cz + 1, nz - 1); ++z) {
        for (int y = std::max(cy - 1, 0); free && y <= std::min(cy + 1, nxy - 1); ++y) {
          for (int xx = std::max(cx - 1, 0); free && xx <= std::min(cx + 1, nxy - 1); ++xx) {
            for (std::int32_t k = head[(static_cast<std::size_t>(z) * nxy + y) * nxy + xx]; k >= 0;
                 k = next[k]) {
              if (dem::norm2(centres[k] - x) < 4.0 * r0 * r0) {
                free = false;
                break;
              }
            }
          }
        }
      }
      if (!free) continue;
      const std::size_t c = (static_cast<std::size_t>(cz) * nxy + cy) * nxy + cx;
      next.push_back(head[c]);
      head[c] = static_cast<std::int32_t>(centres.size());
      centres.push_back(x);
      placed = true;
    }
    if (!placed) {
      throw SpecError(
          "specimen", "n_balls",
          fmt::format("could place only {} of {} balls at the reduced radius {:.3g} mm; expected "
                      "fewer balls or a larger [generation] radius_multiplier",
                      i, s.n_balls, r0 * 1e3));
    }
  }
  dem::Particles p;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    p.add(static_cast<std::int64_t>(i + 1), centres[i], r0, s.density_kg_m3(), 0);
  }
  return p;
}

dem::Particles given_balls(const CaseSpec& spec) {
  const SpecimenSpec& s = spec.specimen;
  if (s.balls.empty() || static_cast<std::int64_t>(s.balls.size()) != s.n_balls) {
    throw SpecError("specimen", "balls_file",
                    fmt::format("{} holds {} balls, expected n_balls = {}", s.balls_file,
                                s.balls.size(), s.n_balls));
  }
  dem::Particles p;
  for (const GivenBall& b : s.balls) p.add(b.id, b.position_m, b.radius_m, s.density_kg_m3(), 0);
  return p;
}

bool given_at_final_radius(const SpecimenSpec& s) {
  const double r_final = 0.5 * s.ball_diameter_m;
  return std::all_of(s.balls.begin(), s.balls.end(), [&](const GivenBall& b) {
    return std::abs(b.radius_m - r_final) <= kFinalRadiusTolerance * r_final;
  });
}

}  // namespace dss
