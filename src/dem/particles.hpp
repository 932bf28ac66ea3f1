// Particles: the balls as one structure of arrays. Every array has one entry per ball, in the
// current (spatially sorted) order; `tag` is the dense stable index (0..N-1, order of creation)
// that contact history and restarts key on, and `id` the user's own identifier written to outputs.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/memory_items.hpp"
#include "dem/vec3.hpp"

namespace dem {

struct Particles {
  std::vector<std::int64_t> id;    // user identifier (from the input file)
  std::vector<std::uint32_t> tag;  // stable dense index, 0..N-1
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;  // at the half step t - dt/2 (central differences)
  std::vector<Vec3> spin_rad_s;    // angular velocity, at the half step
  std::vector<Vec3> force_N;       // resultant force at time t
  std::vector<Vec3> torque_N_m;    // resultant torque at time t
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> inv_mass_per_kg;
  std::vector<double> inv_inertia_per_kg_m2;  // sphere: I = 2/5 m r^2
  std::vector<std::uint16_t> material;        // index into the material table

  std::size_t size() const { return position_m.size(); }

  // Appends one ball at rest; mass and inertia follow from density and radius.
  void add(std::int64_t user_id, const Vec3& position, double radius, double density_kg_m3,
           std::uint16_t material_index, const Vec3& velocity = {});

  // Sets a ball's radius, keeping its density (mass and inertia follow).
  void set_radius(std::size_t i, double radius, double density_kg_m3);

  // Reorders every array so that new index k holds old index order[k]; the balls whose indices
  // `order` leaves out are dropped (tags are left as they were).
  void permute(const std::vector<std::uint32_t>& order);

  // Bytes held by the arrays (their capacities), array by array.
  void add_memory_items(std::vector<MemoryItem>& items) const;
};

// Mass of a sphere of the given radius and density, kg.
double sphere_mass(double radius_m, double density_kg_m3);

}  // namespace dem
