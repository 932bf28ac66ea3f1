// Small builders shared by the verification tests: one material, walls, the thread count, and
// (from the unit tests' helpers) a scratch folder and a way to run the dssdem program. Every test
// builds its engine state directly with the dem API.
#pragma once

#include <omp.h>

#include <string>

#include "../unit/scratch_files.hpp"
#include "dem/material.hpp"
#include "dem/walls.hpp"

namespace verification {

// A ball material with kn = ks = stiffness (the ball-property convention of DESIGN.md).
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

}  // namespace verification
