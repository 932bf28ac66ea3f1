#include "dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem/pass/force_pass.hpp"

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
      neighbors_(settings.skin_m > 0.0 ? settings.skin_m : default_skin(particles_)),
      pass_(std::make_unique<pass::PassState>()) {
  settings_.skin_m = neighbors_.skin_m();
}

Simulation::Simulation(const Simulation& other)
    : particles_(other.particles_),
      materials_(other.materials_),
      walls_(other.walls_),
      settings_(other.settings_),
      neighbors_(other.neighbors_),
      pass_(std::make_unique<pass::PassState>(*other.pass_)),
      time_s_(other.time_s_),
      step_(other.step_),
      shared_region_steps_(other.shared_region_steps_),
      profiling_(other.profiling_),
      profile_(other.profile_) {}

Simulation& Simulation::operator=(const Simulation& other) {
  if (this != &other) *this = Simulation(other);
  return *this;
}

Simulation::Simulation(Simulation&& other) noexcept = default;
Simulation& Simulation::operator=(Simulation&& other) noexcept = default;
Simulation::~Simulation() = default;

pass::EngineState Simulation::engine_state() {
  return pass::EngineState{
      particles_, materials_, walls_, neighbors_, *pass_, settings_.gravity_m_s2, settings_.dt_s};
}

Particles& Simulation::particles() {
  pass::sync_particles(particles_, *pass_);
  pass_->state_current = false;
  pass_->near.current = false;
  return particles_;
}

const Particles& Simulation::particles() const {
  pass::sync_particles(particles_, *pass_);  // logically const: the same state, written out
  return particles_;
}

NeighborList& Simulation::neighbors() {
  pass_->near.put_back(neighbors_);
  pass_->near.current = false;
  return neighbors_;
}

const NeighborList& Simulation::neighbors() const {
  pass_->near.put_back(neighbors_);  // logically const: the histories are the same values
  return neighbors_;
}

std::uint64_t Simulation::lookahead_misses() const {
  return pass_->lookahead_misses;
}
std::uint64_t Simulation::near_pair_sorts() const {
  return pass_->near.sorts;
}

void Simulation::rebuild_if_needed() {
  if (neighbors_.needs_rebuild() || neighbors_.walls.size() != walls_.size()) {
    pass::sync_particles(particles_, *pass_);  // the rebuild reads and reorders the arrays
    pass_->near.put_back(neighbors_);          // the rebuild carries every pair's history over
    neighbors_.rebuild(particles_, walls_);
  }
}

void Simulation::compute_forces() {
  rebuild_if_needed();
  pass::compute_contact_forces(engine_state());
}

void Simulation::step() {
  // Forces at t, then velocities to t + dt/2 and positions to t + dt, fused in one sweep.
  const double t0 = profiling_ ? omp_get_wtime() : 0.0;
  rebuild_if_needed();
  const double t1 = profiling_ ? omp_get_wtime() : 0.0;
  const double moved_m = pass::compute_forces_and_integrate(engine_state());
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
  const pass::StepHooks hooks{[this](double ahead_m) {
                                return !neighbors_.needs_rebuild(ahead_m) &&
                                       neighbors_.walls.size() == walls_.size();
                              },
                              [this] { advance(); },
                              [this](double moved_m) {
                                note_moved(moved_m);
                                ++shared_region_steps_;
                              }};
  const std::int64_t done = pass::integrate_steps(engine_state(), steps, hooks);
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
  pass_->near_margin_of_skin = fraction_of_skin;
  pass_->near.current = false;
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
  pass_->shares_fixed = !shares.empty();
  pass_->thread_share = std::move(shares);
}

template <class NewRadius>
void Simulation::set_radii(NewRadius new_radius) {
  pass::sync_particles(particles_, *pass_);
  pass_->state_current = false;
  double growth = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = particles_.radius_m[i];
    const double density = particles_.mass_kg[i] / sphere_mass(r, 1.0);
    const double r_new = new_radius(r);
    particles_.set_radius(i, r_new, density);
    growth = std::max(growth, std::abs(r_new - r));
  }
  neighbors_.note_radius_growth(growth);
  pass_->near.growth_m += growth;
}

void Simulation::scale_radii(double factor) {
  set_radii([factor](double r) { return r * factor; });
}

void Simulation::grow_radii_towards(double target_m, double fraction) {
  set_radii([=](double r) { return fraction >= 1.0 ? target_m : r + (target_m - r) * fraction; });
}

std::size_t Simulation::memory_bytes() const {
  return memory_total(memory_items());
}

std::size_t Simulation::step_memory_bytes() const {
  return memory_total(memory_items(), true);
}

std::vector<MemoryItem> Simulation::memory_items() const {
  std::vector<MemoryItem> items;
  particles_.add_memory_items(items);
  neighbors_.add_memory_items(items);
  const pass::PassState& s = *pass_;
  // The force pass's records and sums (and the copies' slots after them), the threads' crossing
  // zones (the sweep's partners and the crossing pairs at each thread's last blocks, only with
  // several threads), the wall candidates' results and the scratch: all per step.
  add_memory_item(items, "pass: ball state", s.ball_state, true);
  add_memory_item(items, "pass: ball material", s.ball_material, true);
  add_memory_item(items, "pass: ball sum", s.ball_sum, true);
  std::size_t zone_bytes = 0;
  for (const pass::CrossingZone& z : s.crossing_zone) {
    zone_bytes += (z.sweep_partner.capacity() + z.crossing_pair.capacity()) * sizeof(std::uint32_t);
  }
  items.push_back({"pass: crossing zones", zone_bytes, true});
  add_memory_item(items, "pass: reached balls", s.reached_ball, true);
  add_memory_item(items, "pass: reach marks", s.reach_mark, true);
  add_memory_item(items, "pass: pair pack", s.pair_pack, true);
  add_memory_item(items, "pass: wall shares", s.wall_share, true);
  add_memory_item(items, "pass: wall block loads", s.wall_block_load, true);
  add_memory_item(items, "pass: wall constants", s.wall_constants, true);
  add_memory_item(items, "pass: wall block first", s.wall_block_first, true);
  s.near.add_memory_items(items);
  return items;
}

}  // namespace dem
