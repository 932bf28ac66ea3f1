// Whole-assembly measures: energies, coordination, unbalanced force.
#pragma once

#include "dem/simulation.hpp"

namespace dem {

struct Energies {
  double kinetic_J = 0.0;  // translational + rotational, from the half-step velocities
  double elastic_J = 0.0;  // normal and shear springs of ball-ball and ball-wall contacts
  double gravity_J = 0.0;  // -sum m g.x (zero reference at the origin)
};

Energies energies(const Simulation& sim);

// Kinetic energy with the velocities v(t) = (v(t - dt/2) + v(t + dt/2)) / 2, given the previous
// half-step velocities: the value that pairs with positions at t for an energy balance.
double kinetic_energy_at_full_step(const Particles& p, const std::vector<Vec3>& velocity_before,
                                   const std::vector<Vec3>& spin_before);

struct ContactCounts {
  std::size_t ball_ball = 0;
  std::size_t ball_wall = 0;
  // PFC's coordination number: 2 * ball-ball contacts + ball-wall contacts, per ball.
  double coordination() const;
  std::size_t balls = 0;
};

ContactCounts contact_counts(const Simulation& sim);

// PFC's unbalanced force ratio: mean |resultant force on a ball| over mean |contact force|.
double unbalanced_force_ratio(const Simulation& sim);

}  // namespace dem
