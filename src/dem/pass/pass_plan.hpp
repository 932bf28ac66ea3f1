// A force pass's plan: what every thread of the pass reads (PassPlan), made by one thread before
// the pass (make_pass_plan()), and where each thread's run of blocks starts (run_start()). A pass
// is made in three parts, so that one parallel region can hold many passes (integrate_steps): the
// plan, then each thread's part (run_pass_thread(), pass_thread.hpp), then the totals once all
// are done (finish_pass(), pass_totals.hpp). See docs/ARCHITECTURE.md, "The force pass".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/leapfrog.hpp"
#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/pass/pair_kernel.hpp"
#include "dem/pass/pass_state.hpp"
#include "dem/pass/spin_barrier.hpp"
#include "dem/pass/wall_kernel.hpp"
#include "dem/walls.hpp"

namespace dem::pass {

inline constexpr std::uint32_t kBallBlock = 128;  // balls per unit of work (about 500 pairs)

// Per thread, in PassState::pair_pack: one pair chunk and one wall chunk.
inline constexpr std::size_t kScratchDoubles =
    (sizeof(PairChunk) + sizeof(WallChunk)) / sizeof(double);

// The sweep prefetches the records and sums of the partners of the pairs this far ahead, where
// the balls' records and sums (160 B a ball) pass 64 MiB, far beyond the last-level cache a core
// gets (on the machine of docs/PERFORMANCE.md 4-8 MiB). Measured there: 12-14 % off a step at
// 10^6 balls; at 10^5 (16 MB) 3-7 % more, and at 10^4 17 % more, where the partners come from the
// cache anyway and the prefetches are only more instructions. Prefetching changes no value.
inline constexpr std::int64_t kPrefetchPairs = 256;
inline constexpr std::size_t kPrefetchAboveBytes = std::size_t{64} << 20;

struct PassPlan {
  const MaterialTable* mt = nullptr;
  const LeapfrogSettings* move = nullptr;  // null: forces only
  double dt = 0.0;
  std::size_t n = 0, blocks = 0;  // n == 0: nothing to do (no balls, or no list yet)
  bool records_current = false;   // false: the sweeps first copy the balls' state
  bool prefetch = false;  // the sweep prefetches its partners' records and sums (kPrefetchPairs)
  bool uniform = false;   // one material
  ContactModel model = ContactModel::linear;  // the contact law of every pair and wall
  // With rolling resistance (some pair of materials or some wall resists rolling): the list keeps
  // rolling histories and the kernels take them.
  bool rolling = false;
  MassRange known;  // the masses' range, when the records are current
  // Per thread, the slots for the copies of the balls its pairs reach beyond its run: as many as
  // the near pairs of any block's predecessors reach past its first ball (found by the sort).
  std::uint32_t copy_width = 0;
  std::uint64_t number = 0;  // this pass's number, for the threads' flags
  std::uint32_t spins = SpinBarrier::kDefaultSpinsBeforeYield;  // before a waiting thread yields
  std::vector<double> share;     // each thread's fraction of the pairs (empty: equal)
  std::vector<WallShape> shape;  // the walls where they are at this pass
  std::vector<Vec3> wall_spin;   // and their angular velocities, rad/s
  // In a run of passes with no barrier between them (integrate_steps): the pass before (its
  // number; 0 when there is none, or when it ended before this one began) and its shares, whose
  // sweeps may still be under way as this pass starts.
  std::uint64_t previous = 0;
  std::vector<double> previous_share;
  std::size_t parity = 0;  // which half of the per-pass arrays is this pass's
  std::size_t slots = 0;   // threads the per-thread arrays have room for
};

// Sets `plan` up for the next pass (its vectors keep their storage). With `previous`, the pass
// follows that one in the same run of passes (integrate_steps), whose sweeps may still be going
// on: it then writes nothing that they read, and the pass is next_pass_ready_in_team().
void make_pass_plan(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                    NeighborList& nl, double dt, PassState& scratch, const LeapfrogSettings* move,
                    PassPlan& plan, const PassPlan* previous);

// The first block of thread `thread`'s run of `threads`: contiguous runs of blocks, each with its
// share of the pairs (the pairs are the work), equal shares unless `share` has one per thread.
std::size_t run_start(const std::vector<double>& share, const std::uint32_t* block_first,
                      std::size_t blocks, std::size_t thread, std::size_t threads);

// True when the next pass's set-up has no parallel work of its own (a sort of the near pairs, and
// the copy of the positions before it) and nothing in it can throw: then it may be made inside a
// parallel region, its set-up on one thread. This one for a pass that starts a run of passes: the
// records must be as the last pass left them.
bool pass_ready_in_team(const Particles& p, const NeighborList& nl, const PassState& scratch);
// The same for a pass that follows one of the same run (which leaves the records current), once
// every ball has moved `ahead_m` further.
bool next_pass_ready_in_team(const Particles& p, const NeighborList& nl, const PassState& scratch,
                             double ahead_m);

// How long the pass's waits spin before they yield (see pass_plan.cpp).
std::uint32_t pass_barrier_spins(PassState& scratch);

}  // namespace dem::pass
