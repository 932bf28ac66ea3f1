// Simulation: the engine. It owns the balls (Particles), their materials (MaterialTable), the
// walls, the neighbour list with the contacts' shear history and the clock, and advances them by
// time steps: step() one at a time, run(n) many. The force pass that makes a step (contact
// forces, then each ball's move) lives in dem/pass/ (docs/ARCHITECTURE.md, "The force pass");
// this type owns the data and orders the passes.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "dem/material.hpp"
#include "dem/memory_items.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

namespace pass {
struct PassState;    // the force pass's records and scratch, kept between steps
struct EngineState;  // what a pass reads and writes (references to the members below)
}  // namespace pass

struct SimulationSettings {
  double dt_s = 1.0e-6;
  Vec3 gravity_m_s2;
  double skin_m = 0.0;  // neighbour skin; 0 means 10 % of the largest ball diameter
};

// Wall-clock seconds spent in the parts of Simulation::step() since profiling was switched on.
struct StepProfile {
  double rebuild_s = 0.0;  // neighbour-list rebuilds (spatial sort, pair and wall lists, history)
  double forces_s = 0.0;   // contact forces, summing them per ball and the leapfrog update
  double walls_s = 0.0;    // wall motion and the rebuild trigger (run()'s runs of steps in one
                           // region count them in forces_s)
  std::int64_t steps = 0;
};

class Simulation {
 public:
  Simulation(Particles particles, MaterialTable materials, std::vector<Wall> walls,
             SimulationSettings settings);
  // A copy carries the force pass's state too, so it steps on to the same bits. A moved-from
  // Simulation may only be assigned to or destroyed.
  Simulation(const Simulation& other);
  Simulation& operator=(const Simulation& other);
  Simulation(Simulation&& other) noexcept;
  Simulation& operator=(Simulation&& other) noexcept;
  ~Simulation();

  // --- The balls. Writable access makes the next pass copy the balls' state afresh.
  Particles& particles();
  // Read access brings the particle arrays up to date first (the force pass keeps the balls'
  // state in its own records while the engine steps): take the reference afresh after each step,
  // a reference kept across steps is not updated. It writes the arrays when they lag, so two
  // threads must not call it at once on one Simulation right after a step.
  const Particles& particles() const;
  // Changes every ball's radius by `factor`, keeping density (radius expansion).
  void scale_radii(double factor);
  // Moves every ball's radius the given fraction of its way to `target_m` (1: to it exactly),
  // keeping density: balls of different radii grown to one, each linearly from its own radius
  // when the fraction of step s of n is 1 / (n - s + 1).
  void grow_radii_towards(double target_m, double fraction);

  // --- Materials and walls.
  const MaterialTable& materials() const { return materials_; }
  void set_materials(MaterialTable m) { materials_ = std::move(m); }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }

  // --- The neighbour list, with every pair's current shear history (the force pass keeps the
  // near pairs' histories in its own contiguous copy and puts them back here first). Writable
  // access also makes the next pass sort its near pairs out afresh.
  NeighborList& neighbors();
  const NeighborList& neighbors() const;

  // --- Settings and clock.
  const SimulationSettings& settings() const { return settings_; }
  void set_time_step(double dt_s) { settings_.dt_s = dt_s; }
  void set_gravity(const Vec3& g) { settings_.gravity_m_s2 = g; }
  double time_s() const { return time_s_; }
  std::int64_t step_count() const { return step_; }
  void set_clock(double time_s, std::int64_t step) {
    time_s_ = time_s;
    step_ = step;
  }

  // --- Stepping.
  // Advances the state by one time step: forces at t, velocities to t + dt/2, positions to t + dt.
  void step();
  // `steps` steps, the same as as many step() calls bit for bit, and faster with several threads:
  // runs of steps that need no neighbour rebuild and no sort of the near pairs share one parallel
  // region (pass::integrate_steps).
  void run(std::int64_t steps);
  // Computes contact forces for the current positions without advancing (for diagnostics); the
  // shear history moves on exactly as in a step, so call it only where a step would follow.
  void compute_forces();

  // --- Read-outs of how the engine ran.
  // How many of the steps so far run() made inside shared parallel regions.
  std::int64_t steps_in_shared_regions() const { return shared_region_steps_; }
  // Steps that run() made in a shared region on a look-ahead that fell short: zero unless a
  // ball's step more than doubles from one step to the next just as the rebuild or near-pair
  // trigger is reached; each may part run() from step() by a step's rebuild or sort.
  std::uint64_t lookahead_misses() const;
  // How often the force pass has sorted out its near pairs.
  std::uint64_t near_pair_sorts() const;
  // Bytes held by the balls, the neighbour list and the force pass (their capacities): in total,
  // those of the arrays a step touches (MemoryItem::per_step), and array by array.
  std::size_t memory_bytes() const;
  std::size_t step_memory_bytes() const;
  std::vector<MemoryItem> memory_items() const;
  // Timing of step()'s parts (a clock read between passes; off by default).
  void set_profiling(bool on) { profiling_ = on; }
  const StepProfile& profile() const { return profile_; }
  void reset_profile() { profile_ = StepProfile{}; }

  // --- Tuning, for tests and experiments: the results do not depend on either.
  // The force pass evaluates the pairs whose gap is below this fraction of the skin and sorts
  // them out again as the balls move (default 0.125); >= 1 evaluates every pair of the list.
  void set_near_margin(double fraction_of_skin);
  // Fixes each thread's fraction of the force pass's pairs (they must be positive; they are
  // normalised to sum 1); empty: back to shares balanced by the threads' measured speeds, the
  // default.
  void set_thread_shares(std::vector<double> shares);

 private:
  // Sets every ball's radius to new_radius(r), keeping its density, and tells the neighbour
  // list how far the largest one grew (scale_radii, grow_radii_towards).
  template <class NewRadius>
  void set_radii(NewRadius new_radius);
  // Rebuilds the neighbour list when the displacement trigger (or a change of walls) asks for it,
  // with the particle arrays and the near pairs' histories brought up to date first.
  void rebuild_if_needed();
  // The rest of a step after its force pass (which moved a ball at most `moved_m` since the build):
  // the rebuild trigger (note_moved), the walls' motion and the clock (advance).
  void end_step(double moved_m) {
    note_moved(moved_m);
    advance();
  }
  void note_moved(double moved_m) { neighbors_.note_max_displacement(moved_m); }
  void advance();
  // Steps in one parallel region until `steps` are done or one needs a rebuild or a near-pair
  // sort; returns how many were done.
  std::int64_t run_in_one_region(std::int64_t steps);
  pass::EngineState engine_state();

  // mutable: the const particles() writes the force pass's records out to the arrays.
  mutable Particles particles_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  SimulationSettings settings_;
  // mutable: the const neighbors() puts the force pass's live histories back into the list.
  mutable NeighborList neighbors_;
  std::unique_ptr<pass::PassState> pass_;  // never null, but in a moved-from Simulation
  double time_s_ = 0.0;
  std::int64_t step_ = 0;
  std::int64_t shared_region_steps_ = 0;
  bool profiling_ = false;
  StepProfile profile_;
};

}  // namespace dem
