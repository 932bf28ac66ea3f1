// The force pass as Simulation uses it: the contact forces of the balls and walls and, in the
// same sweep, each ball's step (docs/ARCHITECTURE.md, "The force pass"). The pass keeps its
// state between steps in a PassState: the balls' records, their sums, the near pairs.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/pass/pass_state.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem::pass {

// The engine's state that a pass reads and writes, and the step it takes.
struct EngineState {
  Particles& particles;
  const MaterialTable& materials;
  std::vector<Wall>& walls;
  NeighborList& neighbors;
  PassState& pass;
  Vec3 gravity_m_s2;
  double dt_s = 0.0;
};

// What a run of passes (integrate_steps) asks of its caller, all on one thread while the others
// go on:
//  - `may_step(ahead_m)` before each pass: may it be made, if every ball may have moved `ahead_m`
//    further than `finished` has reported? (0 before the first pass; before the others, twice the
//    largest step of a ball in the last pass reported, as that pass's successor is not reported
//    yet; where that answers false, the pass under way is reported first and it is asked again
//    with 0.)
//  - `advanced()` after each pass, before the next is set up: the walls' motion, the clock.
//  - `finished(displacement)` once every thread has finished a pass, in order, with its result (m,
//    as compute_forces_and_integrate() returns it). For every pass but the first, may_step(0)
//    is then asked again, with advanced() of the pass after it not yet called; false counts a
//    look-ahead miss (PassState::lookahead_misses) and stops the loop.
// They may move the walls but not change the balls, materials or stiffnesses.
struct StepHooks {
  std::function<bool(double)> may_step;
  std::function<void()> advanced;
  std::function<void(double)> finished;
};

// Writes the state that the force pass keeps in its records and sums out to the particle arrays,
// where PassState::particles_behind says they lag; nothing to do otherwise.
void sync_particles(Particles& particles, PassState& pass);

// Pair and wall contact forces into particles.force_N / torque_N_m (overwritten) and wall loads
// (engine.gravity_m_s2 unused).
void compute_contact_forces(const EngineState& engine);

// The time step's main pass: the contact forces of compute_contact_forces() and, in the same
// sweep over the balls, each one's central-difference update (leapfrog.hpp). Returns the largest
// displacement of a ball since the last neighbour build, m. The new state stays in the pass's
// records (particles_behind): call sync_particles() before reading the particles.
double compute_forces_and_integrate(const EngineState& engine);

// Up to `max_steps` passes of compute_forces_and_integrate(), one after the other, in a single
// OpenMP parallel region with no barrier between them: a region per step costs a fork and a join
// (libgomp's make a system call each), and a barrier per step makes every step wait for its
// slowest thread. The loop calls `hooks` as StepHooks says, and stops before a pass whose set-up
// has parallel work of its own (the near pairs' sort, a fresh copy of the balls' state), which
// the next compute_forces_and_integrate() does. Returns the passes made; the results are those of
// as many calls of compute_forces_and_integrate(), bit for bit. An exception from a hook ends the
// loop after the pass under way and is thrown once every pass made is finished (the hooks stop at
// the one that threw).
std::int64_t integrate_steps(const EngineState& engine, std::int64_t max_steps,
                             const StepHooks& hooks);

}  // namespace dem::pass
