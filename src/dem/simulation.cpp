#include "dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

void Simulation::rebuild_if_needed() {
  if (neighbors_.needs_rebuild() || neighbors_.walls.size() != walls_.size()) {
    sync_particles(particles_, scratch_);  // the rebuild reads and reorders the arrays
    scratch_.near.put_back(neighbors_);    // the rebuild carries every pair's history over
    neighbors_.rebuild(particles_, walls_);
  }
}

void Simulation::compute_forces() {
  rebuild_if_needed();
  compute_contact_forces(particles_, materials_, walls_, neighbors_, settings_.dt_s, scratch_);
}

void Simulation::step() {
  // Forces at t, then velocities to t + dt/2 and positions to t + dt, fused in one sweep.
  const double t0 = profiling_ ? omp_get_wtime() : 0.0;
  rebuild_if_needed();
  const double t1 = profiling_ ? omp_get_wtime() : 0.0;
  const double moved_m = compute_forces_and_integrate(
      particles_, materials_, walls_, neighbors_, settings_.gravity_m_s2, settings_.dt_s, scratch_);
  const double t2 = profiling_ ? omp_get_wtime() : 0.0;
  end_step(moved_m);
  if (profiling_) {
    profile_.rebuild_s += t1 - t0;
    profile_.forces_s += t2 - t1;
    profile_.walls_s += omp_get_wtime() - t2;
    ++profile_.steps;
  }
}

void Simulation::advance() {
  const double dt = settings_.dt_s;
  if (!walls_.empty()) {
    double moved = 0.0;
    for (Wall& w : walls_) {
      moved = std::max(
          moved, w.displacement_bound(dt, neighbors_.bounds_centre_m, neighbors_.bounds_radius_m));
      w.advance(dt);
    }
    neighbors_.note_wall_displacement(moved);
  }
  time_s_ += dt;
  ++step_;
}

std::int64_t Simulation::run_in_one_region(std::int64_t steps) {
  const double t0 = profiling_ ? omp_get_wtime() : 0.0;
  const std::int64_t done = integrate_steps(
      particles_, materials_, walls_, neighbors_, settings_.gravity_m_s2, settings_.dt_s, scratch_,
      steps,
      [this](double ahead_m) {
        return !neighbors_.needs_rebuild(ahead_m) && neighbors_.walls.size() == walls_.size();
      },
      [this] { advance(); },
      [this](double moved_m) {
        note_moved(moved_m);
        ++shared_region_steps_;
      });
  if (profiling_) {
    profile_.forces_s += omp_get_wtime() - t0;
    profile_.steps += done;
  }
  return done;
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t done = 0; done < steps;) {
    done += run_in_one_region(steps - done);
    if (done < steps) {
      step();  // a rebuild or a sort of the near pairs, with their own parallel loops
      ++done;
    }
  }
}

void Simulation::set_near_margin(double fraction_of_skin) {
  if (!(fraction_of_skin > 0.0) || !std::isfinite(fraction_of_skin)) {
    throw std::invalid_argument(
        "set_near_margin: the fraction of the skin must be positive and finite");
  }
  scratch_.near_margin_of_skin = fraction_of_skin;
  scratch_.near.current = false;
}

void Simulation::set_thread_shares(std::vector<double> shares) {
  double total = 0.0;
  for (double s : shares) {
    if (!(s > 0.0) || !std::isfinite(s)) {
      throw std::invalid_argument("set_thread_shares: every share must be positive and finite");
    }
    total += s;
  }
  for (double& s : shares) s /= total;
  scratch_.shares_fixed = !shares.empty();
  scratch_.thread_share = std::move(shares);
}

void Simulation::scale_radii(double factor) {
  sync_particles(particles_, scratch_);
  scratch_.state_current = false;
  double growth = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = particles_.radius_m[i];
    const double density = particles_.mass_kg[i] / sphere_mass(r, 1.0);
    particles_.set_radius(i, r * factor, density);
    growth = std::max(growth, std::abs(r * factor - r));
  }
  neighbors_.note_radius_growth(growth);
  scratch_.near.growth_m += growth;
}

std::size_t Simulation::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return particles_.memory_bytes() + neighbors_.memory_bytes() + bytes(scratch_.ball_state) +
         bytes(scratch_.ball_material) + bytes(scratch_.ball_sum) + bytes(scratch_.sweep_partner) +
         bytes(scratch_.crossing_pair) + bytes(scratch_.reached_ball) + bytes(scratch_.reach_mark) +
         bytes(scratch_.pair_pack) + bytes(scratch_.wall_share) + bytes(scratch_.wall_block_load) +
         bytes(scratch_.wall_constants) + bytes(scratch_.wall_block_first) +
         scratch_.near.memory_bytes();
}

}  // namespace dem
