#include "dss/pluviation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>

#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/simulation_failure.hpp"

namespace dss {

namespace {

// Uniform in [0, 1) from the top 53 bits: the same numbers from every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double ball_volume_m3(double d) {
  return std::numbers::pi / 6.0 * d * d * d;
}

// A batch's own random numbers: its places do not depend on how the run got to it.
std::mt19937_64 batch_rng(std::uint64_t seed, std::int64_t batch) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(batch), 0x706c7576u};  // "pluv"
  return std::mt19937_64(seq);
}

constexpr int kMaxAttempts = 20000;

}  // namespace

RainPlan rain_plan(const CaseSpec& spec) {
  const SpecimenSpec& s = spec.specimen;
  const GenerationSpec& g = spec.generation;
  const double area = std::numbers::pi * 0.25 * s.diameter_m * s.diameter_m;
  const double d_max = largest_diameter_m(s);
  RainPlan p;
  p.balls = static_cast<std::int64_t>(
      std::ceil(kRainFillFraction * area * (s.height_m + d_max) / mean_ball_volume_m3(s)));
  p.z_specimen_top_m = 0.5 * s.height_m;
  const double loose_height =
      static_cast<double>(p.balls) * mean_ball_volume_m3(s) / (area * kLooseFillFraction);
  p.zone_bottom_m = -0.5 * s.height_m + loose_height + d_max;
  p.zone_top_m = p.zone_bottom_m + kZoneDepthOverDmax * d_max;
  p.lid_m = p.zone_top_m + d_max;
  p.drop_speed_m_s = std::sqrt(2.0 * kGravity_m_s2 * g.drop_height_m);
  // A batch every time the slowest balls of the zone (its top's) take to fall through it, so
  // that each batch finds the zone empty.
  const double v_top = fall_speed_m_s(spec, p, p.zone_top_m);
  const double interval = kZoneDepthOverDmax * d_max / v_top;
  p.steps_per_batch = std::max<std::int64_t>(1, std::llround(std::ceil(interval / g.dt_s)));
  p.batch_mass_kg =
      g.deposition_rate_kg_m2_s * area * static_cast<double>(p.steps_per_batch) * g.dt_s;
  p.stream_fill = p.batch_mass_kg / s.density_kg_m3() / (area * (p.zone_top_m - p.zone_bottom_m));
  return p;
}

double fall_speed_m_s(const CaseSpec& spec, const RainPlan& plan, double z_m) {
  const double fall = spec.generation.drop_height_m - (z_m - plan.z_specimen_top_m);
  return std::sqrt(2.0 * kGravity_m_s2 * std::max(fall, 0.0));
}

std::vector<double> rain_diameters(const CaseSpec& spec, const RainPlan& plan) {
  SpecimenSpec s = spec.specimen;
  s.n_balls = plan.balls;
  std::vector<double> d = draw_diameters(s);
  // Fisher-Yates from the seed (draw_diameters gives them largest first).
  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ull);
  for (std::size_t i = d.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i));
    std::swap(d[i - 1], d[std::min(j, i - 1)]);
  }
  return d;
}

std::vector<std::int64_t> batch_starts(const CaseSpec& spec, const RainPlan& plan,
                                       const std::vector<double>& diameters_m) {
  const double density = spec.specimen.density_kg_m3();
  std::vector<std::int64_t> starts{0};
  double before = 0.0;
  for (std::size_t i = 0; i < diameters_m.size(); ++i) {
    const auto batch = static_cast<std::int64_t>(before / plan.batch_mass_kg);
    while (static_cast<std::int64_t>(starts.size()) <= batch) {
      starts.push_back(static_cast<std::int64_t>(i));
    }
    before += density * ball_volume_m3(diameters_m[i]);
  }
  starts.push_back(static_cast<std::int64_t>(diameters_m.size()));
  return starts;
}

dem::Particles rain_batch(const dem::Particles& present, const CaseSpec& spec, const RainPlan& plan,
                          const std::vector<double>& diameters_m,
                          const std::vector<std::int64_t>& starts, std::int64_t batch) {
  dem::Particles out;
  const SpecimenSpec& s = spec.specimen;
  const double r_max = 0.5 * largest_diameter_m(s);
  // The balls that may reach into the zone (bounces, a deposit grown too high).
  std::vector<dem::Vec3> near_x;
  std::vector<double> near_r;
  for (std::size_t i = 0; i < present.size(); ++i) {
    const dem::Vec3& x = present.position_m[i];
    if (x.z + present.radius_m[i] + r_max > plan.zone_bottom_m &&
        x.z - present.radius_m[i] - r_max < plan.zone_top_m) {
      near_x.push_back(x);
      near_r.push_back(present.radius_m[i]);
    }
  }
  std::mt19937_64 rng = batch_rng(s.seed, batch);
  const std::int64_t first = starts[static_cast<std::size_t>(batch)],
                     end = starts[static_cast<std::size_t>(batch) + 1];
  for (std::int64_t i = first; i < end; ++i) {
    const double r = 0.5 * diameters_m[static_cast<std::size_t>(i)];
    const double R = 0.5 * s.diameter_m - r;
    bool placed = false;
    for (int attempt = 0; attempt < kMaxAttempts && !placed; ++attempt) {
      const double rho = R * std::sqrt(uniform01(rng));
      const double phi = 2.0 * std::numbers::pi * uniform01(rng);
      const dem::Vec3 x{rho * std::cos(phi), rho * std::sin(phi),
                        plan.zone_bottom_m + r +
                            (plan.zone_top_m - plan.zone_bottom_m - 2.0 * r) * uniform01(rng)};
      bool free = true;
      for (std::size_t k = 0; free && k < near_x.size(); ++k) {
        const double reach = r + near_r[k];
        free = dem::norm2(near_x[k] - x) >= reach * reach;
      }
      if (!free) continue;
      near_x.push_back(x);
      near_r.push_back(r);
      out.add(i + 1, x, r, s.density_kg_m3(), 0, {0.0, 0.0, -fall_speed_m_s(spec, plan, x.z)});
      placed = true;
    }
    if (!placed) {
      throw SimulationFailure(fmt::format(
          "generate stage: no free place for ball {} of pluviation batch {} in the insertion zone "
          "({:.4g} to {:.4g} mm): the deposit or the falling stream fills it; a lower [generation] "
          "deposition_rate_kg_per_m2_s thins the stream",
          i + 1, batch, plan.zone_bottom_m * 1e3, plan.zone_top_m * 1e3));
    }
  }
  return out;
}

}  // namespace dss
