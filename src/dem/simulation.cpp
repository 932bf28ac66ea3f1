#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

namespace {
double default_skin(const Particles& p) {
  double r_max = 0.0;
  for (double r : p.radius_m) r_max = std::max(r_max, r);
  return 0.2 * r_max;  // 10 % of the largest diameter
}
}  // namespace

Simulation::Simulation(Particles particles, MaterialTable materials, std::vector<Wall> walls,
                       SimulationSettings settings)
    : particles_(std::move(particles)),
      materials_(std::move(materials)),
      walls_(std::move(walls)),
      settings_(settings),
      neighbors_(settings.skin_m > 0.0 ? settings.skin_m : default_skin(particles_)) {
  settings_.skin_m = neighbors_.skin_m();
}

void Simulation::compute_forces() {
  if (neighbors_.needs_rebuild() || neighbors_.walls.size() != walls_.size()) {
    neighbors_.rebuild(particles_, walls_);
  }
  compute_contact_forces(particles_, materials_, walls_, neighbors_, settings_.dt_s, scratch_);
}

void Simulation::step() {
  compute_forces();
  const double dt = settings_.dt_s;
  neighbors_.note_max_displacement(integrate(particles_, materials_.damping(),
                                             settings_.gravity_m_s2, dt,
                                             neighbors_.position_at_build_m));
  if (!walls_.empty()) {
    double moved = 0.0;
    for (Wall& w : walls_) {
      moved = std::max(moved, w.displacement_bound(dt, neighbors_.bounds_centre_m,
                                                   neighbors_.bounds_radius_m));
      w.advance(dt);
    }
    neighbors_.note_wall_displacement(moved);
  }
  time_s_ += dt;
  ++step_;
}

void Simulation::scale_radii(double factor) {
  double growth = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = particles_.radius_m[i];
    const double density = particles_.mass_kg[i] / sphere_mass(r, 1.0);
    particles_.set_radius(i, r * factor, density);
    growth = std::max(growth, std::abs(r * factor - r));
  }
  neighbors_.note_radius_growth(growth);
}

}  // namespace dem
