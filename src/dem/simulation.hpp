// Simulation: the engine's state (balls, walls, materials, neighbour list, clock) and its time step.
// The force and integration passes live in forces.cpp and integrator.cpp; this type only owns the
// data and orders the passes.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

struct SimulationSettings {
  double dt_s = 1.0e-6;
  Vec3 gravity_m_s2;
  double skin_m = 0.0;  // neighbour skin; 0 means 10 % of the largest ball diameter
};

// What a pair hands to its partner j (the owner i keeps its own share in registers).
struct PartnerShare {
  Vec3 force_N;
  Vec3 torque_N_m;
};

// Scratch of the force pass, kept between steps to avoid allocation.
struct ForceScratch {
  std::vector<PartnerShare> partner_share;  // one per pair of the neighbour list
  std::vector<WallLoad> wall_block_load;    // one per fixed block of wall candidates
};

class Simulation {
 public:
  Simulation(Particles particles, MaterialTable materials, std::vector<Wall> walls,
             SimulationSettings settings);

  // Advances the state by one time step: forces at t, velocities to t + dt/2, positions to t + dt.
  void step();
  void run(std::int64_t steps) {
    for (std::int64_t s = 0; s < steps; ++s) step();
  }
  // Computes contact forces for the current positions without advancing (for diagnostics); the
  // shear history moves on exactly as in a step, so call it only where a step would follow.
  void compute_forces();

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  void set_materials(MaterialTable m) { materials_ = std::move(m); }
  NeighborList& neighbors() { return neighbors_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const SimulationSettings& settings() const { return settings_; }
  void set_time_step(double dt_s) { settings_.dt_s = dt_s; }
  void set_gravity(const Vec3& g) { settings_.gravity_m_s2 = g; }

  double time_s() const { return time_s_; }
  std::int64_t step_count() const { return step_; }
  void set_clock(double time_s, std::int64_t step) { time_s_ = time_s; step_ = step; }

  // Changes every ball's radius by `factor`, keeping density (radius expansion).
  void scale_radii(double factor);

 private:
  Particles particles_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  SimulationSettings settings_;
  NeighborList neighbors_;
  ForceScratch scratch_;
  double time_s_ = 0.0;
  std::int64_t step_ = 0;
};

// Pair and wall contact forces into particles.force_N / torque_N_m (overwritten) and wall loads.
void compute_contact_forces(Particles& particles, const MaterialTable& materials,
                            std::vector<Wall>& walls, NeighborList& neighbors, double dt_s,
                            ForceScratch& scratch);

// Central-difference update of velocities and positions (gravity and local damping included);
// returns the largest displacement of a ball since the last neighbour build, m.
double integrate(Particles& particles, const Damping& damping, const Vec3& gravity_m_s2,
                 double dt_s, const std::vector<Vec3>& position_at_build_m);

}  // namespace dem
