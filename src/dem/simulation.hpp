// Simulation: the engine's state (balls, walls, materials, neighbour list, clock) and its time
// step. The force and integration passes live in forces.cpp and integrator.cpp; this type only owns
// the data and orders the passes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dem/material.hpp"
#include "dem/near_pairs.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/spin_barrier.hpp"
#include "dem/walls.hpp"

namespace dem {

struct SimulationSettings {
  double dt_s = 1.0e-6;
  Vec3 gravity_m_s2;
  double skin_m = 0.0;  // neighbour skin; 0 means 10 % of the largest ball diameter
};

// A ball's state at the start of the force pass, as the pair kernel reads it: position and
// radius, velocity and inverse mass, spin (m, m/s, 1/kg, rad/s). One record per ball, so that
// reading a partner touches two cache lines rather than five arrays (measured: the copy pays for
// itself, the kernel is 20 % faster with it).
struct alignas(32) BallState {
  double value[12];  // x y z r | vx vy vz 1/m | wx wy wz (pad)
};

// The crossing pairs a thread found for its run in a pass (ForceScratch::crossing_layout): valid
// while the near pairs (their sort count), the run and the copies' first slot stay the same.
struct CrossingLayout {
  std::uint64_t sorts = static_cast<std::uint64_t>(-1);
  std::size_t b_begin = 0, b_end = 0;
  std::uint32_t slot = 0;
  std::uint32_t pairs = 0;   // crossing pairs
  std::uint32_t copies = 0;  // balls they reach
};

// A ball's running sum of its pair forces during the force pass: one cache line, so that the
// pass adds a pair's force and torque to it with one SIMD instruction.
struct alignas(64) BallSum {
  Vec3 force_N;
  Vec3 torque_N_m;
  double unused[2] = {0.0, 0.0};
};

// The range of the balls' masses and inverse masses: where all are equal, the force pass takes
// the square root of m* once (the pairs' from 1/m, the walls' from m, as their lanes would).
struct MassRange {
  double inv_lo = 0.0, inv_hi = 0.0;  // 1/kg
  double lo = 0.0, hi = 0.0;          // kg
};

// One ball-wall candidate's result, read back by its ball (one cache line, as the wall kernel
// writes it from its lanes).
struct alignas(64) WallShare {
  Vec3 force_N;                 // on the ball
  Vec3 torque_N_m;              // on the ball
  double normal_force_N = 0.0;  // |normal part|, for the wall's mean pressure
  double touching = 0.0;        // 1 or 0
};

// The largest squared distances the balls of one thread's part of a pass moved: since the last
// neighbour build, since the near pairs were sorted out, and in the pass's step (m^2).
struct PassDisplacement {
  double since_build_m2 = 0.0;
  double since_near_m2 = 0.0;
  double step_m2 = 0.0;
};

// Scratch of the force pass, kept between steps to avoid allocation.
struct ForceScratch {
  // One per ball (state_balls of them), then per thread the slots for the copies of the balls
  // that its pairs read in later threads' runs (forces.cpp, PassPlan::copy_width).
  std::vector<BallState> ball_state;
  std::vector<std::uint16_t> ball_material;  // the material of each of ball_state's records
  std::size_t state_balls = 0;
  // One sum per ball: between passes it holds the ball's force and torque from the last pass (see
  // particles_behind); a pass clears each sum shortly before its first contribution arrives.
  std::vector<BallSum> ball_sum;
  std::vector<double> pair_pack;              // per thread: the packed inputs of one block of pairs
  std::vector<WallShare> wall_share;          // one per wall candidate (NeighborList::wall_slot)
  std::vector<WallLoad> wall_block_load;      // per wall and block of balls
  std::vector<PairConstants> wall_constants;  // per wall and ball material
  // The pairs the pass evaluates, and the first partner not reached by owners before each block.
  NearPairs near;
  double near_margin_of_skin = 0.125;  // NearPairs::margin_m as a fraction of the skin
  // Where each wall's candidates of each block of balls start (remade after each rebuild).
  std::vector<std::uint32_t> wall_block_first;
  // Per near pair, at a thread's last blocks: the partner as the sweep reads it (the slot of its
  // copy where the partner is in a later thread's run).
  std::vector<std::uint32_t> sweep_partner;
  // Per thread: its crossing pairs (at its blocks' places in crossing_pair), the balls they reach
  // (as offsets from the thread's run end, copy_width places each in reached_ball; reach_mark is
  // the scan's scratch), and for which near pairs and run they were found.
  std::vector<std::uint32_t> crossing_pair, reached_ball;
  std::vector<std::uint8_t> reach_mark;
  std::vector<CrossingLayout> crossing_layout;
  SpinFlags crossing_done;  // per thread: the last pass whose crossing pairs it has summed
  // Per thread, in a run of passes without a barrier between them (integrate_steps): how far its
  // sweep has come (pass number << 32, plus the blocks before its next one), and the last pass it
  // has finished.
  SpinFlags progress, pass_done;
  std::uint64_t passes = 0;
  // The largest distance a ball moved in the last moving pass's step, m (integrate_steps looks
  // one step ahead with it).
  double last_step_m = 0.0;
  // Passes that integrate_steps made although the displacement trigger, once the pass before was
  // known, would have stopped first (its look-ahead fell short): each may part its results from
  // those of step() by one pass's rebuild or sort. Zero unless a ball's step more than doubles
  // from one step to the next as a trigger is reached.
  std::uint64_t lookahead_misses = 0;
  std::size_t layout_build = static_cast<std::size_t>(-1);
  const std::uint32_t* layout_partner = nullptr;
  // ball_state as the last pass left it: each ball's record written as it moved, so that the next
  // pass need not copy them again. Valid only while nothing else touched the balls (Simulation
  // clears it whenever it hands out the particles for writing) and the list was not rebuilt.
  bool state_current = false;
  std::size_t state_build = static_cast<std::size_t>(-1);
  MassRange mass_range;  // over the balls, as the records were last copied
  // While true, the particles' positions, velocities and spins are those of the records (which
  // are then current) and their forces and torques those of ball_sum, and the particle
  // arrays themselves are out of date: the moving pass writes each ball's state only once, into
  // its record, and leaves its force and torque in its sum (measured: 5-8 % more particle-steps/s
  // on 1 thread than writing the arrays as well). sync_particles() brings the arrays up to date.
  bool particles_behind = false;
  // Each thread's fraction of the sweep's pairs (empty: equal shares). After every pass with more
  // than one thread it moves toward the threads' measured speeds (pairs per second of sweep), so
  // that a thread on a slower or busier core is given fewer; unless `shares_fixed`, which keeps
  // them as set. The results do not depend on the split (forces.cpp, Determinism).
  std::vector<double> thread_share;
  bool shares_fixed = false;
  // Per pass parity (a pass's number modulo 2, as two passes may be under way at once) and thread:
  std::vector<double> thread_seconds;          // its sweep's wall time, s (waits left out)
  std::vector<double> thread_end_s;            // when it finished the pass (omp_get_wtime()), s
  std::vector<std::uint32_t> thread_pairs;     // the pairs of its run
  std::vector<PassDisplacement> thread_moved;  // how far its balls moved
  std::vector<MassRange> thread_mass_range;    // per thread: its balls' masses
  int processors = 0;                          // omp_get_num_procs(), counted at the first pass
};

// Wall-clock seconds spent in the parts of Simulation::step() since profiling was switched on.
struct StepProfile {
  double rebuild_s = 0.0;  // neighbour-list rebuilds (spatial sort, pair and wall lists, history)
  double forces_s = 0.0;   // contact forces, summing them per ball and the leapfrog update
  double walls_s = 0.0;    // wall motion and the rebuild trigger (run()'s runs of steps in one
                           // region count them in forces_s)
  std::int64_t steps = 0;
};

// Writes the state that the force pass keeps in its records and sums out to the particle arrays,
// where ForceScratch::particles_behind says they lag; nothing to do otherwise.
void sync_particles(Particles& particles, ForceScratch& scratch);

class Simulation {
 public:
  Simulation(Particles particles, MaterialTable materials, std::vector<Wall> walls,
             SimulationSettings settings);

  // Advances the state by one time step: forces at t, velocities to t + dt/2, positions to t + dt.
  void step();
  // `steps` steps, the same as as many step() calls bit for bit, and faster with several threads:
  // runs of steps that need no neighbour rebuild and no sort of the near pairs share one parallel
  // region (integrate_steps).
  void run(std::int64_t steps);
  // How many of the steps so far run() made inside shared parallel regions.
  std::int64_t steps_in_shared_regions() const { return shared_region_steps_; }
  // Steps that run() made in a shared region on a look-ahead that fell short (integrate_steps):
  // zero unless a ball's step more than doubles from one step to the next just as the rebuild
  // or near-pair trigger is reached; each may part run() from step() by a step's rebuild or sort.
  std::uint64_t lookahead_misses() const { return scratch_.lookahead_misses; }
  // Computes contact forces for the current positions without advancing (for diagnostics); the
  // shear history moves on exactly as in a step, so call it only where a step would follow.
  void compute_forces();

  // Writable access: the force pass then copies the balls' state afresh (ForceScratch).
  Particles& particles() {
    sync_particles(particles_, scratch_);
    scratch_.state_current = false;
    scratch_.near.current = false;
    return particles_;
  }
  // Read access brings the particle arrays up to date first (ForceScratch::particles_behind):
  // take the reference afresh after each step, a reference kept across steps is not updated.
  // It writes the arrays when they lag, so two threads must not call it at once on one
  // Simulation right after a step.
  const Particles& particles() const {
    sync_particles(particles_, scratch_);  // logically const: the same state, written out
    return particles_;
  }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  void set_materials(MaterialTable m) { materials_ = std::move(m); }
  // The neighbour list with every pair's current shear history: the force pass keeps the near
  // pairs' histories in its own contiguous copy (NearPairs) and puts them back here first.
  // Writable access also makes the next pass sort its near pairs out afresh.
  NeighborList& neighbors() {
    scratch_.near.put_back(neighbors_);
    scratch_.near.current = false;
    return neighbors_;
  }
  const NeighborList& neighbors() const {
    scratch_.near.put_back(neighbors_);  // logically const: the histories are the same values
    return neighbors_;
  }
  const SimulationSettings& settings() const { return settings_; }
  void set_time_step(double dt_s) { settings_.dt_s = dt_s; }
  void set_gravity(const Vec3& g) { settings_.gravity_m_s2 = g; }

  double time_s() const { return time_s_; }
  std::int64_t step_count() const { return step_; }
  void set_clock(double time_s, std::int64_t step) {
    time_s_ = time_s;
    step_ = step;
  }

  // Changes every ball's radius by `factor`, keeping density (radius expansion).
  void scale_radii(double factor);

  // Bytes held by the balls, the neighbour list and the force scratch (their capacities).
  std::size_t memory_bytes() const;

  // The force pass evaluates the pairs whose gap is below this fraction of the skin and sorts
  // them out again as the balls move (NearPairs; default 0.125). The results do not depend on it;
  // >= 1 evaluates every pair of the list.
  void set_near_margin(double fraction_of_skin);
  std::uint64_t near_pair_sorts() const { return scratch_.near.sorts; }

  // Fixes each thread's fraction of the force pass's pairs (they must be positive; they are
  // normalised to sum 1); empty: back to shares balanced by the threads' measured speeds, the
  // default. For tests and experiments: the results are the same for any split.
  void set_thread_shares(std::vector<double> shares);

  // Timing of step()'s parts (a clock read between passes; off by default).
  void set_profiling(bool on) { profiling_ = on; }
  const StepProfile& profile() const { return profile_; }
  void reset_profile() { profile_ = StepProfile{}; }

 private:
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

  // mutable: the const particles() writes the records' state out to the arrays.
  mutable Particles particles_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  SimulationSettings settings_;
  // mutable: the const neighbors() puts the force pass's live histories back into the list.
  mutable NeighborList neighbors_;
  mutable ForceScratch scratch_;
  double time_s_ = 0.0;
  std::int64_t step_ = 0;
  std::int64_t shared_region_steps_ = 0;
  bool profiling_ = false;
  StepProfile profile_;
};

// Pair and wall contact forces into particles.force_N / torque_N_m (overwritten) and wall loads.
void compute_contact_forces(Particles& particles, const MaterialTable& materials,
                            std::vector<Wall>& walls, NeighborList& neighbors, double dt_s,
                            ForceScratch& scratch);

// The time step's main pass: the contact forces of compute_contact_forces() and, in the same
// sweep over the balls, each one's central-difference update (as integrate()). Returns the
// largest displacement of a ball since the last neighbour build, m. The new state stays in the
// scratch's records (particles_behind): call sync_particles() before reading the particles.
double compute_forces_and_integrate(Particles& particles, const MaterialTable& materials,
                                    std::vector<Wall>& walls, NeighborList& neighbors,
                                    const Vec3& gravity_m_s2, double dt_s, ForceScratch& scratch);

// Up to `max_steps` passes of compute_forces_and_integrate(), one after the other, in a single
// OpenMP parallel region with no barrier between them: a region per step costs a fork and a join
// (libgomp's make a system call each, over a microsecond on a virtual machine), and a barrier per
// step makes every step wait for its slowest thread. Three calls, all on one thread while the
// others go on:
//  - `may_step(ahead_m)` before each pass: may it be made, if every ball may have moved `ahead_m`
//    further than `finished` has reported? (0 before the first pass; before the others, twice the
//    largest step of a ball in the last pass reported, as that pass's successor is not reported
//    yet; where that answers false, the pass under way is reported first and it is asked again
//    with 0.) The loop also stops before a pass whose set-up has parallel work of its own (the near
//    pairs' sort, a fresh copy of the balls' state), which the next
//    compute_forces_and_integrate() does.
//  - `advanced()` after each pass, before the next is set up: the walls' motion, the clock.
//  - `finished(displacement)` once every thread has finished a pass, in order, with its result (m,
//    as compute_forces_and_integrate() returns it). For every pass but the first, may_step(0)
//    is then asked again, with advanced() of the pass after it not yet called; false counts a
//    look-ahead miss (ForceScratch::lookahead_misses) and stops the loop.
// They may move the walls but not change the balls, materials or stiffnesses. Returns the passes
// made; the results are those of as many calls of compute_forces_and_integrate(), bit for bit. An
// exception from a call ends the loop after the pass under way and is thrown once every pass
// made is finished (the calls stop at the one that threw).
std::int64_t integrate_steps(Particles& particles, const MaterialTable& materials,
                             std::vector<Wall>& walls, NeighborList& neighbors,
                             const Vec3& gravity_m_s2, double dt_s, ForceScratch& scratch,
                             std::int64_t max_steps, const std::function<bool(double)>& may_step,
                             const std::function<void()>& advanced,
                             const std::function<void(double)>& finished);

// Central-difference update of velocities and positions (gravity and local damping included);
// returns the largest displacement of a ball since the last neighbour build, m.
double integrate(Particles& particles, const Damping& damping, const Vec3& gravity_m_s2,
                 double dt_s, const std::vector<Vec3>& position_at_build_m);

}  // namespace dem
