// The force pass's state between passes (PassState) and the records it keeps per ball, per
// wall candidate and per thread; only the pass's own files see them (Simulation holds a PassState
// behind a pointer, see force_pass.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/pass/near_pairs.hpp"
#include "dem/pass/spin_barrier.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem::pass {

// A ball's state at the start of the force pass, as the pair kernel reads it: position and
// radius, velocity and inverse mass, spin (m, m/s, 1/kg, rad/s). One record per ball, so that
// reading a partner touches two cache lines rather than five arrays.
struct alignas(32) BallState {
  double value[12];  // x y z r | vx vy vz 1/m | wx wy wz (pad)
};

// The crossing pairs a thread found for its run in a pass (PassState::crossing_layout): valid
// while the near pairs (their sort count), the run and the copies' first slot stay the same.
struct CrossingLayout {
  std::uint64_t sorts = static_cast<std::uint64_t>(-1);
  std::size_t b_begin = 0, b_end = 0;
  std::uint32_t slot = 0;
  std::uint32_t pairs = 0;   // crossing pairs
  std::uint32_t copies = 0;  // balls they reach
};

// A thread's own arrays for the near pairs of its run's last blocks, from block b_cross on (the
// crossing zone, where pairs may reach balls of a later thread's run), grown by the thread
// itself as its zone needs: for each pair of the zone, the partner as the sweep reads it (the
// slot of its copy where the partner is in a later thread's run), and the zone's crossing pairs.
// Sized by the zone, not by all the near pairs, as the zone is a slab of cells of the run's end.
struct alignas(64) CrossingZone {
  std::vector<std::uint32_t> sweep_partner;
  std::vector<std::uint32_t> crossing_pair;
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
  // The contact's tangent normal stiffness (k_n; Hertz: 2 E* a), for the wall's servo gain; 0
  // where the ball does not touch.
  double normal_stiffness_N_per_m = 0.0;
};

// The largest squared distances the balls of one thread's part of a pass moved: since the last
// neighbour build, since the near pairs were sorted out, and in the pass's step (m^2).
struct PassDisplacement {
  double since_build_m2 = 0.0;
  double since_near_m2 = 0.0;
  double step_m2 = 0.0;
};

// The force pass's state and scratch, kept between steps to avoid allocation (Simulation holds
// one).
struct PassState {
  // One per ball (state_balls of them), then per thread the slots for the copies of the balls
  // that its pairs read in later threads' runs (PassPlan::copy_width).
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
  // Per thread: the near pairs of its last blocks as its sweep reads them and its crossing pairs
  // (CrossingZone), the balls they reach (as offsets from the thread's run end, copy_width places
  // each in reached_ball; reach_mark is the scan's scratch), and for which near pairs and run they
  // were found.
  std::vector<CrossingZone> crossing_zone;
  std::vector<std::uint32_t> reached_ball;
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
  // its record, and leaves its force and torque in its sum. sync_particles() brings the arrays up
  // to date.
  bool particles_behind = false;
  // Each thread's fraction of the sweep's pairs (empty: equal shares). After every pass with more
  // than one thread it moves toward the threads' measured speeds (pairs per second of sweep), so
  // that a thread on a slower or busier core is given fewer; unless `shares_fixed`, which keeps
  // them as set. The results do not depend on the split (docs/ARCHITECTURE.md, "The force pass").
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

}  // namespace dem::pass
