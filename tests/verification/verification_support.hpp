// Small builders shared by the verification tests: one material, walls, a falling column, the
// thread count, and
// (from the unit tests' helpers) a scratch folder and a way to run the dssdem program. Every test
// builds its engine state directly with the dem API.
#pragma once

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../unit/scratch_files.hpp"
#include "dem/material.hpp"
#include "dem/simulation.hpp"
#include "dem/time_step.hpp"
#include "dem/walls.hpp"

namespace verification {

// A ball material with kn = ks = stiffness (the ball-property convention of docs/PHYSICS.md).
inline dem::Material ball_material(double density_kg_m3, double stiffness_N_per_m,
                                   double friction) {
  dem::Material m;
  m.density_kg_m3 = density_kg_m3;
  m.normal_stiffness_N_per_m = stiffness_N_per_m;
  m.shear_stiffness_N_per_m = stiffness_N_per_m;
  m.friction = friction;
  return m;
}

inline dem::Wall plane_wall(const std::string& name, const dem::Vec3& point,
                            const dem::Vec3& normal, double stiffness_N_per_m, double friction,
                            const dem::Vec3& velocity = {}) {
  dem::PlaneWall p;
  p.point_m = point;
  p.normal = dem::normalized(normal);
  p.velocity_m_s = velocity;
  return dem::Wall{name, p, stiffness_N_per_m, stiffness_N_per_m, friction, {}};
}

// A cylinder about the z axis through `centre`, balls inside.
inline dem::Wall z_cylinder_wall(const std::string& name, const dem::Vec3& centre, double radius_m,
                                 double stiffness_N_per_m, double friction) {
  dem::CylinderWall c;
  c.center_m = centre;
  c.axis = {0.0, 0.0, 1.0};
  c.radius_m = radius_m;
  c.spin_point_m = centre;
  return dem::Wall{name, c, stiffness_N_per_m, stiffness_N_per_m, friction, {}};
}

// Sets the OpenMP thread count for the lifetime of the object, then restores it.
class ThreadCount {
 public:
  explicit ThreadCount(int n) : previous_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(previous_); }
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

 private:
  int previous_;
};

// Scratch folders, file reads and writes and running the program, shared with the unit tests.
using test_files::quoted;
using test_files::read_text;
using test_files::run_command;
using test_files::ScratchDir;
using test_files::write_text;

// Balls (radius 0.8-1.0 mm, random small velocities) on a square grid of `half_width` cells each
// side of the axis and `layers` high, those inside a frictional cylinder of `cylinder_radius_m`,
// falling under gravity onto a frictional floor: contacts between balls and with both walls,
// normal and shear dashpots, spins. dt is a quarter of the critical step.
inline dem::Simulation falling_column(std::uint64_t seed, int half_width, int layers,
                                      double cylinder_radius_m, dem::Damping damping) {
  constexpr double density = 2670.0, stiffness = 1.0e4, spacing = 2.1e-3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radius(0.8e-3, 1.0e-3), jitter(-0.05e-3, 0.05e-3),
      speed(-0.05, 0.05);
  dem::Particles p;
  for (int layer = 0; layer < layers; ++layer) {
    for (int i = -half_width; i < half_width; ++i) {
      for (int j = -half_width; j < half_width; ++j) {
        const double x = (i + 0.5) * spacing, y = (j + 0.5) * spacing;
        if (std::hypot(x, y) > cylinder_radius_m - 1.2e-3) continue;
        p.add(static_cast<std::int64_t>(p.size()) + 1000,
              {x + jitter(rng), y + jitter(rng), 1.0e-3 + layer * spacing}, radius(rng), density, 0,
              {speed(rng), speed(rng), speed(rng)});
      }
    }
  }
  std::vector<dem::Wall> walls = {
      plane_wall("floor", {}, {0.0, 0.0, 1.0}, stiffness, 0.4),
      z_cylinder_wall("lateral", {}, cylinder_radius_m, stiffness, 0.2)};
  dem::MaterialTable mt({ball_material(density, stiffness, 0.5)}, damping);
  dem::SimulationSettings s;
  s.dt_s = 0.25 * dem::critical_time_step(p, mt, walls).dt_s;
  s.gravity_m_s2 = {0.0, 0.0, -9.81};
  return dem::Simulation(std::move(p), std::move(mt), std::move(walls), s);
}

// "" when a and b are equal bit for bit, else "what of `which`: a vs b" with every digit.
inline std::string vec3_difference(const std::string& what, const std::string& which,
                                   const dem::Vec3& a, const dem::Vec3& b) {
  if (std::memcmp(&a, &b, sizeof(dem::Vec3)) == 0) return "";
  char text[256];
  std::snprintf(text, sizeof text, "%s of %s: (%.17g, %.17g, %.17g) vs (%.17g, %.17g, %.17g)",
                what.c_str(), which.c_str(), a.x, a.y, a.z, b.x, b.y, b.z);
  return text;
}

// "" when two runs of the same balls hold the same forces, positions, velocities and spins bit for
// bit, ball by ball (matched by tag: the order in memory is the neighbour list's business), else
// the first difference, forces first.
inline std::string ball_difference(const dem::Simulation& a, const dem::Simulation& b) {
  const dem::Particles &p = a.particles(), &q = b.particles();
  if (p.size() != q.size()) return "ball counts differ";
  std::vector<std::size_t> in_q(q.size());
  for (std::size_t j = 0; j < q.size(); ++j) in_q[q.tag[j]] = j;
  const std::pair<const char*, std::vector<dem::Vec3> dem::Particles::*> fields[] = {
      {"force", &dem::Particles::force_N},
      {"position", &dem::Particles::position_m},
      {"velocity", &dem::Particles::velocity_m_s},
      {"spin", &dem::Particles::spin_rad_s}};
  for (const auto& [name, field] : fields) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::string d = vec3_difference(name, "tag " + std::to_string(p.tag[i]), (p.*field)[i],
                                            (q.*field)[in_q[p.tag[i]]]);
      if (!d.empty()) return d;
    }
  }
  return "";
}

}  // namespace verification
