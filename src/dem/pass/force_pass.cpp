// The force pass: ball-ball contacts over the half neighbour list and ball-wall contacts, both
// through the one contact law (linear_contact_law.hpp); each ball then sums what its contacts
// left for it and, in the time step, moves.
//
// Shape of the pass: one OpenMP parallel region per step, or one for a run of steps
// (integrate_steps, which Simulation::run() uses) with no barrier between the passes: a thread
// starts its next pass as soon as the threads whose balls it needs are far enough, waiting on
// their flags (spin_barrier.hpp). The kernel reads each ball's state from one record per ball
// (BallState: two cache lines per partner, not five arrays); the records are copied from the
// particles only when the last pass did not leave them current (PassState::state_current). The
// balls are cut into fixed blocks of 128, and each thread takes a contiguous run of blocks with its
// share of the pairs (shares that follow the threads' measured speeds, thread_balance.hpp, so that
// a slower or busier core gets fewer). A thread first evaluates its crossing pairs, those whose
// partner is in a later thread's run, and adds them to those partners' sums (see run_pass_thread).
// Then it finds the wall contacts of its run's balls (each wall's candidates in fixed chunks: the
// shape's geometry and the contact law on SIMD lanes, 2 x 8 candidates at a time) into one record
// per candidate (WallShare; wall_kernel.cpp), and sweeps its blocks; for each block:
//  1. its near pairs (those its balls own that may touch, NearPairs), in fixed chunks of 128:
//     the contact law on SIMD lanes, 2 x 8 pairs at a time (new shear history, force, n x F,
//     both arms), then each pair added to its two balls' running sums, one SIMD multiply-add per
//     ball (the owner's sum kept in a register while its pairs last; pair_kernel.cpp);
//  2. its balls' wall records, added to their sums, wall by wall;
//  3. each of its balls takes its leapfrog step (on lanes) from its record and writes the record
//     back for the next pass (ball_moves.cpp); its sum stays as its force and torque. The
//     particle arrays are written only when someone reads them (sync_particles(),
//     PassState::particles_behind).
// A ball's sum receives its partner pairs first (their owners come earlier in the sweep), then
// its own pairs in list order, then its walls in wall order; and a ball may move as soon as the
// sweep has passed it, every pair that reads it being done (an earlier thread's sweep reads a copy
// of it). Only one thread writes a ball's sum at a time, in that order, so there are no locks,
// atomics or per-thread copies of the forces.
//
// Determinism: every sum takes the same terms in the same order, fixed by the lists alone, with
// the same roundings (the partner half of a crossing pair is added as the sweep would add it), and
// a pair's arithmetic depends only on its inputs; so 1 and N threads give bitwise equal results,
// whatever the split between threads (which follows their timings, so differs from run to run).
// Every pair and wall candidate goes through the same SIMD instructions, lane by lane alike (a
// short group fills its spare lanes with copies), so a crossing pair evaluated again in a
// gathered chunk gives the same bits as in its block. A ball moves on lanes or alone depending on
// where a thread's range starts; both forms are one template (leapfrog.hpp) and round alike
// (ThreadDeterminism checks it, also for splits moved every step).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "dem/leapfrog.hpp"
#include "dem/pass/ball_moves.hpp"
#include "dem/pass/force_pass.hpp"
#include "dem/pass/lane_records.hpp"
#include "dem/pass/near_pairs.hpp"
#include "dem/pass/pair_kernel.hpp"
#include "dem/pass/spin_barrier.hpp"
#include "dem/pass/thread_balance.hpp"
#include "dem/pass/wall_kernel.hpp"

// See lanes.hpp: lane packs passed by value between inline functions of this file only.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem::pass {

namespace {

using Moved = PassDisplacement;

constexpr std::uint32_t kBallBlock = 128;  // balls per unit of work (about 500 pairs)

// Copies balls [begin, end) into the state records the kernels read, and their materials;
// widens `range` to their masses.
void snapshot_balls(const Particles& p, BallState* __restrict state,
                    std::uint16_t* __restrict material, std::size_t begin, std::size_t end,
                    MassRange& range) {
  for (std::size_t i = begin; i < end; ++i) {
    material[i] = p.material[i];
    range.inv_lo = std::min(range.inv_lo, p.inv_mass_per_kg[i]);
    range.inv_hi = std::max(range.inv_hi, p.inv_mass_per_kg[i]);
    range.lo = std::min(range.lo, p.mass_kg[i]);
    range.hi = std::max(range.hi, p.mass_kg[i]);
    const Vec3& x = p.position_m[i];
    const Vec3& v = p.velocity_m_s[i];
    const Vec3& w = p.spin_rad_s[i];
    state[i] = BallState{
        {x.x, x.y, x.z, p.radius_m[i], v.x, v.y, v.z, p.inv_mass_per_kg[i], w.x, w.y, w.z, 0.0}};
  }
}

// Block layout of the current neighbour list's wall candidates: wall_block_first[w * (blocks +
// 1) + b] is the first candidate of wall w whose ball is in block b or later (candidate lists are
// in ball order).
void make_block_layout(const NeighborList& nl, std::size_t n, PassState& scratch) {
  const std::size_t blocks = (n + kBallBlock - 1) / kBallBlock;
  const std::size_t walls = nl.walls.size();
  scratch.wall_block_first.assign(walls * (blocks + 1), 0);
  for (std::size_t w = 0; w < walls; ++w) {
    const std::vector<std::uint32_t>& ball = nl.walls[w].ball;
    std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
    std::size_t k = 0;
    for (std::size_t b = 0; b <= blocks; ++b) {
      while (k < ball.size() && ball[k] < b * kBallBlock) ++k;
      first[b] = static_cast<std::uint32_t>(k);
    }
    first[blocks] = static_cast<std::uint32_t>(ball.size());
  }
  scratch.layout_build = nl.rebuild_count();
  scratch.layout_partner = nl.partner.data();
}

// How long the pass's barrier spins before it yields: the default while each thread has a core of
// its own, a handful of spins where the team has more threads than the processors it may run on
// (a waiting thread would otherwise spin through the time slice of the thread it waits for). The
// processors are counted once: omp_get_num_procs() asks the kernel for the thread's affinity on
// every call, a system call that a pass per step cannot afford.
std::uint32_t pass_barrier_spins(PassState& scratch) {
  if (scratch.processors == 0) scratch.processors = omp_get_num_procs();
  return omp_get_max_threads() > scratch.processors ? 16 : SpinBarrier::kDefaultSpinsBeforeYield;
}

// Per thread, in PassState::pair_pack: one pair chunk and one wall chunk.
constexpr std::size_t kScratchDoubles = (sizeof(PairChunk) + sizeof(WallChunk)) / sizeof(double);

// One pass, in three parts so that a single parallel region can hold many passes
// (integrate_steps): the set-up by one thread (make_pass_plan), then each thread's crossing pairs
// and sweep (run_pass_thread), then the totals by one thread once all are done (finish_pass).
// The plan holds what all threads read.
struct PassPlan {
  const MaterialTable* mt = nullptr;
  const LeapfrogSettings* move = nullptr;  // null: forces only
  double dt = 0.0;
  std::size_t n = 0, blocks = 0;  // n == 0: nothing to do (no balls, or no list yet)
  bool records_current = false;   // false: the sweeps first copy the balls' state
  bool uniform = false;           // one material
  MassRange known;                // the masses' range, when the records are current
  // Per thread, the slots for the copies of the balls its pairs reach beyond its run: as many as
  // the near pairs of any block's predecessors reach past its first ball (found by the sort).
  std::uint32_t copy_width = 0;
  std::uint64_t number = 0;  // this pass's number, for the threads' flags
  std::uint32_t spins = SpinBarrier::kDefaultSpinsBeforeYield;  // before a waiting thread yields
  std::vector<double> share;     // each thread's fraction of the pairs (empty: equal)
  std::vector<WallShape> shape;  // the walls where they are at this pass
  // In a run of passes with no barrier between them (integrate_steps): the pass before (its
  // number; 0 when there is none, or when it ended before this one began) and its shares, whose
  // sweeps may still be under way as this pass starts.
  std::uint64_t previous = 0;
  std::vector<double> previous_share;
  std::size_t parity = 0;  // which half of the per-pass arrays is this pass's
  std::size_t slots = 0;   // threads the per-thread arrays have room for
};

// The first block of thread `thread`'s run of `threads`: contiguous runs of blocks, each with its
// share of the pairs (the pairs are the work), equal shares unless `share` has one per thread.
std::size_t run_start(const std::vector<double>& share, const std::uint32_t* block_first,
                      std::size_t blocks, std::size_t thread, std::size_t threads) {
  if (thread == 0) return 0;
  if (thread >= threads) return blocks;
  double before = static_cast<double>(thread) / static_cast<double>(threads);
  if (share.size() == threads) {
    before = 0.0;
    for (std::size_t t = 0; t < thread; ++t) before += share[t];
  }
  const auto target = static_cast<std::uint64_t>(static_cast<double>(block_first[blocks]) * before);
  std::size_t lo = 0, hi = blocks;  // first block whose first pair is at or past the target
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (block_first[mid] < target)
      lo = mid + 1;
    else
      hi = mid;
  }
  // The block edge nearest the target: always the one at or past it gave the earlier thread up
  // to a block more than its share, half a block on average, and the shares, which follow the
  // threads' speeds (pairs per second), do not make up for it (measured: thread 0's sweep 3.5
  // us longer than thread 1's on average, of about 240).
  if (lo > 0 && target - block_first[lo - 1] < block_first[lo] - target) --lo;
  return lo;
}

// The records are still those the last pass left (each ball's state written as it moved),
// unless the balls were reordered or touched since.
bool records_current(std::size_t n, const NeighborList& nl, const PassState& scratch) {
  return scratch.state_current && scratch.state_build == nl.rebuild_count() &&
         scratch.state_balls == n;
}

// True when the pass's set-up has no parallel work of its own (a sort of the near pairs, and the
// copy of the positions before it) and nothing in it can throw: then a pass may be made inside a
// parallel region, its set-up on one thread. `ahead_m`: also once every ball has moved that much
// further. `after_pass_in_team`: the pass follows one of the same run, which leaves the records
// current.
bool pass_ready_in_team(const Particles& p, const NeighborList& nl, const PassState& scratch,
                        double ahead_m = 0.0, bool after_pass_in_team = false) {
  const std::size_t n = p.size();
  if (n == 0 || nl.offset.size() != n + 1) return false;
  return (after_pass_in_team || records_current(n, nl, scratch)) &&
         scratch.near.valid_for(nl, kBallBlock, ahead_m);
}

// Sets `plan` up for the next pass (its vectors keep their storage). With `previous`, the pass
// follows that one in the same run of passes (integrate_steps), whose sweeps may still be going
// on: it then writes nothing that they read, and the pass is pass_ready_in_team().
void make_pass_plan(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                    NeighborList& nl, double dt, PassState& scratch, const LeapfrogSettings* move,
                    PassPlan& plan, const PassPlan* previous) {
  plan.mt = &mt;
  plan.move = move;
  plan.dt = dt;
  plan.n = plan.blocks = 0;
  plan.records_current = false;
  plan.uniform = false;
  plan.copy_width = 0;
  plan.previous = previous ? previous->number : 0;
  if (previous) {
    plan.previous_share.assign(previous->share.begin(), previous->share.end());
  } else {
    plan.previous_share.clear();
  }
  plan.share.assign(scratch.thread_share.begin(), scratch.thread_share.end());
  plan.shape.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) plan.shape[w] = walls[w].shape;
  const std::size_t n = p.size();
  if (n == 0 || nl.offset.size() != n + 1) {
    for (Wall& w : walls) w.load = WallLoad{};
    return;
  }
  const std::size_t blocks = (n + kBallBlock - 1) / kBallBlock;
  plan.n = n;
  plan.blocks = blocks;
  if (scratch.layout_build != nl.rebuild_count() || scratch.layout_partner != nl.partner.data() ||
      scratch.wall_block_first.size() != nl.walls.size() * (blocks + 1)) {
    make_block_layout(nl, n, scratch);
  }
  plan.records_current = previous != nullptr || records_current(n, nl, scratch);
  if (!plan.records_current && scratch.particles_behind) {
    throw std::logic_error("force pass: the particles lag records that are no longer current");
  }
  NearPairs& near = scratch.near;
  if (!near.valid_for(nl, kBallBlock)) {
    // The sort reads the positions from the records while they are the balls' state (the
    // particle arrays lag them; copying all of them back first cost about a tenth of the sort).
    const double margin_m = scratch.near_margin_of_skin * nl.skin_m();
    if (plan.records_current) {
      const double* record = scratch.ball_state.data()->value;
      constexpr std::size_t kStride = sizeof(BallState) / sizeof(double);
      near.sort_out(BallPositions{record, kStride, record + 3, kStride}, n, nl, kBallBlock,
                    margin_m);
    } else {
      near.sort_out(p, nl, kBallBlock, margin_m);
    }
  }
  plan.copy_width = near.reach_past_block;
  scratch.wall_share.resize(nl.wall_slot.size());
  // Every block's entry is written by its thread in each pass (two passes' worth).
  scratch.wall_block_load.resize(2 * walls.size() * blocks);
  // Ball-wall constants depend on the wall and the ball's material only: made once per pass, or
  // once per run of passes (its materials and walls' stiffnesses stay; the pass before reads them).
  if (!previous) {
    scratch.wall_constants.resize(walls.size() * mt.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
      for (std::uint16_t m = 0; m < mt.size(); ++m) {
        scratch.wall_constants[w * mt.size() + m] =
            mt.wall_pair(m, walls[w].normal_stiffness_N_per_m, walls[w].shear_stiffness_N_per_m,
                         walls[w].friction);
      }
    }
  }
  plan.uniform = mt.size() == 1;
  // The sums hold the last pass's forces; the sweep clears each one before it first adds to it.
  if (scratch.ball_sum.size() != n) scratch.ball_sum.assign(n, BallSum{});
  // One pair chunk and one wall chunk per thread. A run of passes keeps the first one's count
  // (nothing may be reallocated under the pass before).
  const std::size_t max_threads =
      previous ? previous->slots : static_cast<std::size_t>(omp_get_max_threads());
  plan.slots = max_threads;
  scratch.pair_pack.resize(max_threads * kScratchDoubles + 8);
  scratch.state_current = false;
  // The balls' records and then each thread's copies; grown with some to spare, as the copies'
  // width changes a little with each sort of the near pairs (resizing keeps the records).
  const std::size_t slots = n + max_threads * plan.copy_width;
  if (scratch.ball_state.size() < slots) {
    scratch.ball_state.resize(slots + slots / 16);
    scratch.ball_material.resize(scratch.ball_state.size());
  }
  scratch.state_balls = n;
  if (scratch.sweep_partner.size() < near.pair.size()) {
    scratch.sweep_partner.resize(near.pair.size() + near.pair.size() / 8);
    scratch.crossing_pair.resize(scratch.sweep_partner.size());
  }
  scratch.reached_ball.resize(max_threads * plan.copy_width);
  scratch.reach_mark.resize(max_threads * (plan.copy_width + 1));
  scratch.crossing_layout.resize(max_threads);
  scratch.crossing_done.ensure(max_threads);
  scratch.progress.ensure(max_threads);
  scratch.pass_done.ensure(max_threads);
  plan.number = ++scratch.passes;
  plan.parity = plan.number % 2;
  plan.spins = pass_barrier_spins(scratch);
  // Each thread of the team writes its own entries in every pass; finish_pass reads the team's.
  scratch.thread_seconds.resize(2 * max_threads);
  scratch.thread_end_s.resize(2 * max_threads);
  scratch.thread_pairs.resize(2 * max_threads);
  scratch.thread_moved.resize(2 * max_threads);
  scratch.thread_mass_range.resize(max_threads);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  plan.known = plan.records_current ? scratch.mass_range : MassRange{kInf, -kInf, kInf, -kInf};
}

// Thread `me` of `threads` (every thread of the region calls it, with the same `barrier`): its
// crossing pairs, its run's walls and its sweep. The barrier is needed only where the plan's
// records are not current (each thread then copies a part of the balls first); a run of passes
// (integrate_steps) has only passes whose records are current (pass_ready_in_team), and passes
// none.
//
// The runs are contiguous, in ball order, so a thread's pairs (owner in its run, partner further
// on) can reach into later threads' runs but never into earlier ones: those are its crossing
// pairs, a few hundred at the boundary. Their partners' sums must receive them before anything of
// the partner's own thread (their owners come first in the sweep order), and the partners may not
// move before the pairs have read them. So each thread but the last first takes copies of the
// balls its pairs reach beyond its run (into slots after the balls' records), evaluates its
// crossing pairs on its own (a gathered chunk, the shear histories left as they are) and adds their
// partners' halves to those sums, then raises its flag. A thread sweeps once the flag of the
// thread before it is up, if that one's pairs reach its run. The earlier thread's sweep evaluates
// the crossing pairs again, for its owners' sums and the histories, from the copies (through
// sweep_partner): the same inputs, so the same bits, while the partners may already have moved.
// Where runs are shorter than the pairs' reach, the crossing pairs of two threads reach the same
// balls: the later thread then takes its turn after the earlier one (a chain of flags).
void run_pass_thread(const PassPlan& plan, Particles& p, std::vector<Wall>& walls, NeighborList& nl,
                     PassState& scratch, std::size_t me, std::size_t threads,
                     SpinBarrier* barrier) {
  const std::size_t n = plan.n, blocks = plan.blocks;
  if (n == 0) return;
  const MaterialTable& mt = *plan.mt;
  const LeapfrogSettings* move = plan.move;
  const double dt = plan.dt;
  const bool uniform = plan.uniform;
  NearPairs& near = scratch.near;
  Vec3* shear = near.shear.data();  // the near pairs' histories, live from this pass on
  BallSum* sum = scratch.ball_sum.data();
  // The kernel's pairs: the near ones (NearPairs), and per block of balls where they start.
  const std::uint32_t* owner = near.owner.data();
  const std::uint32_t* partner = near.partner.data();
  const std::uint32_t* block_first = near.block_first.data();
  const std::uint32_t* reach = near.block_reach.data();
  const Vec3* near_position = near.position_m.data();
  std::uint16_t* material = scratch.ball_material.data();
  WallShare* wall_share = scratch.wall_share.data();
  BallState* state = scratch.ball_state.data();
  const auto u32 = [](std::size_t v) { return static_cast<std::uint32_t>(v); };

  Moved moved;
  const auto note = [&](const Moved& m) {
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
  };
  // The balls at time t, in the records the pair kernel reads; the sweep then moves them. Each
  // thread copies a fixed part, and all take the masses' range from every part (min and max give
  // the same result in any order).
  MassRange range = plan.known;
  if (!plan.records_current) {
    const std::size_t b0 = blocks * me / threads, b1 = blocks * (me + 1) / threads;
    snapshot_balls(p, state, material, std::min(n, b0 * kBallBlock), std::min(n, b1 * kBallBlock),
                   range);
    scratch.thread_mass_range[me] = range;
    barrier->wait(u32(threads));
    for (std::size_t t = 0; t < threads; ++t) {
      const MassRange& r = scratch.thread_mass_range[t];
      range = {std::min(range.inv_lo, r.inv_lo), std::max(range.inv_hi, r.inv_hi),
               std::min(range.lo, r.lo), std::max(range.hi, r.hi)};
    }
  }
  const bool uniform_mass = range.inv_lo == range.inv_hi;
  const double sqrt_m_eff = std::sqrt(1.0 / (range.inv_lo + range.inv_lo));
  const bool uniform_wall_mass = range.lo == range.hi;
  const double sqrt_wall_m_eff = std::sqrt(range.lo);
  const PairKernel kernel = pair_kernel(uniform, uniform_mass);
  const std::size_t b_begin = run_start(plan.share, block_first, blocks, me, threads);
  const std::size_t b_end = run_start(plan.share, block_first, blocks, me + 1, threads);
  double* base = scratch.pair_pack.data() + me * kScratchDoubles;
  base += (8 - reinterpret_cast<std::uintptr_t>(base) / sizeof(double) % 8) % 8;
  PairChunk* chunk = reinterpret_cast<PairChunk*>(base);
  WallChunk* wall_chunk = reinterpret_cast<WallChunk*>(base + sizeof(PairChunk) / sizeof(double));
  const std::uint32_t first_ball = u32(std::min(n, b_begin * kBallBlock));
  const std::uint32_t end_ball = u32(std::min(n, b_end * kBallBlock));
  // How far the pairs of earlier runs reach (block_reach[0] is 0), and those up to this run's end.
  const std::uint32_t reach_before = reach[b_begin], reach_after = reach[b_end];
  // This run's balls [first_ball, received_end) have had earlier threads' crossing pairs.
  const std::uint32_t received_end = std::clamp(reach_before, first_ball, end_ball);
  const double sweep_start = threads > 1 ? omp_get_wtime() : 0.0;
  double waited = 0.0;
  const auto wait_for = [&](std::size_t thread) {
    const double t0 = omp_get_wtime();
    scratch.crossing_done.wait(thread, plan.number, plan.spins);
    waited += omp_get_wtime() - t0;
  };
  const std::uint64_t progress_base = plan.number << 32;
  scratch.progress.raise(me, progress_base + b_begin);
  if (plan.previous != 0 && threads > 1) {
    // The pass before may still be under way in other threads (integrate_steps). A thread takes
    // its turn after the earlier threads' crossing pairs of this pass, so after their whole pass
    // before; and before it touches a ball that a later thread had in the pass before (in its run
    // or as the partner of a crossing pair), that thread's sweep must have passed the ball. Both
    // ways, what a thread writes in this pass is then no longer read by the pass before.
    const double t0 = omp_get_wtime();
    if (me > 0) scratch.crossing_done.wait(me - 1, plan.number, plan.spins);
    const std::size_t reached_block =
        (std::max<std::size_t>(std::min(n, b_end * kBallBlock), reach[b_end]) + kBallBlock - 1) /
        kBallBlock;
    const std::size_t needed = std::max(b_end, reached_block);
    const std::uint64_t before_base = plan.previous << 32;
    for (std::size_t u = me + 1; u < threads; ++u) {
      const std::size_t u_begin = run_start(plan.previous_share, block_first, blocks, u, threads);
      if (u_begin >= needed) break;
      const std::size_t u_end = run_start(plan.previous_share, block_first, blocks, u + 1, threads);
      scratch.progress.wait(u, before_base + std::min(needed, u_end), plan.spins);
    }
    waited += omp_get_wtime() - t0;
  }
  // The crossing pairs, and the partners as this thread's sweep reads them from block b_cross on.
  std::size_t b_cross = b_end;
  std::uint32_t* sweep_partner = scratch.sweep_partner.data();
  if (me + 1 < threads) {
    if (reach_before > end_ball) wait_for(me - 1);  // the earlier crossing pairs reach past us
    const std::uint32_t slot = u32(n + me * plan.copy_width);  // of ball end_ball's copy
    while (b_cross > b_begin && reach[b_cross] > end_ball) --b_cross;
    // Which pairs cross and which balls they reach change only with the near pairs and the run,
    // which mostly stays from pass to pass: the scan of the run's last blocks for them is kept
    // (the crossing pairs in crossing_pair from the first pair of block b_cross on, the reached
    // balls in reached_ball from the thread's first slot on; both fit there).
    CrossingLayout& layout = scratch.crossing_layout[me];
    std::uint32_t* crossing = scratch.crossing_pair.data() + block_first[b_cross];
    std::uint32_t* reached = scratch.reached_ball.data() + me * plan.copy_width;
    if (layout.sorts != near.sorts || layout.b_begin != b_begin || layout.b_end != b_end ||
        layout.slot != slot) {
      // Marks of the reached balls (one spare, written by the pairs that do not cross), the
      // pairs scanned without a branch on whether they cross (about half do).
      std::uint8_t* mark = scratch.reach_mark.data() + me * (plan.copy_width + 1);
      const std::uint32_t width = reach_after > end_ball ? reach_after - end_ball : 0;
      std::fill(mark, mark + width + 1, std::uint8_t{0});
      std::uint32_t count = 0;
      for (std::uint32_t k = block_first[b_cross]; k < block_first[b_end]; ++k) {
        const std::uint32_t j = partner[k];
        const bool crosses = j >= end_ball;
        sweep_partner[k] = crosses ? slot + (j - end_ball) : j;
        mark[crosses ? j - end_ball : width] = 1;
        crossing[count] = k;
        count += crosses;
      }
      std::uint32_t copies = 0;
      for (std::uint32_t c = 0; c < width; ++c) {
        reached[copies] = c;
        copies += mark[c];
      }
      layout = CrossingLayout{near.sorts, b_begin, b_end, slot, count, copies};
    }
    for (std::uint32_t r = 0; r < layout.copies; ++r) {
      const std::uint32_t c = reached[r];
      state[slot + c] = state[end_ball + c];
      material[slot + c] = material[end_ball + c];
    }
    for (std::uint32_t j = std::max(end_ball, reach_before); j < reach_after; ++j) {
      store_sum(sum[j], Lanes{});  // not yet reached by an earlier thread's crossing pairs
    }
    std::uint32_t gathered_owner[kChunk], gathered_slot[kChunk], gathered_partner[kChunk];
    Vec3 gathered_shear[kChunk];  // the kernel's new histories land here, unused
    for (std::uint32_t c0 = 0; c0 < layout.pairs; c0 += kChunk) {
      const std::uint32_t count = std::min<std::uint32_t>(kChunk, layout.pairs - c0);
      for (std::uint32_t c = 0; c < count; ++c) {
        const std::uint32_t k = crossing[c0 + c];
        gathered_owner[c] = owner[k];
        gathered_slot[c] = sweep_partner[k];
        gathered_partner[c] = partner[k];
        gathered_shear[c] = shear[k];
      }
      kernel(state, gathered_owner, gathered_slot, material, mt, dt, sqrt_m_eff, gathered_shear,
             chunk, 0, count);
      take_crossing(chunk, gathered_partner, sum, count);
    }
    scratch.crossing_done.raise(me, plan.number);
  } else {
    // The last thread scans nothing, and earlier threads may write its blocks' sweep_partner
    // entries: its kept scan, from a pass where it was not last, is no longer valid. The same
    // holds for the threads not in this team (where the runtime gave a team smaller than
    // omp_get_max_threads(); a smaller maximum drops their scans in make_pass_plan). (Written
    // only when there is a scan to drop: the layouts share cache lines.)
    if (scratch.crossing_layout[me].sorts != CrossingLayout{}.sorts) {
      scratch.crossing_layout[me] = CrossingLayout{};
    }
  }
  if (me == 0) {
    for (std::size_t t = threads; t < scratch.crossing_layout.size(); ++t) {
      if (scratch.crossing_layout[t].sorts != CrossingLayout{}.sorts) {
        scratch.crossing_layout[t] = CrossingLayout{};
      }
    }
  }
  // The ball-wall contacts of this run's balls, all at time t (none has moved yet), into their
  // records: a wall's candidates of the whole run in full chunks, since a block holds only a few
  // of them (measured: the walls fell from 7.7 % of the profile to 4.5 %).
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
    WallCandidates& cand = nl.walls[w];
    const PairConstants* per_material = scratch.wall_constants.data() + w * mt.size();
    WallShare* w_share = wall_share + nl.wall_first_slot[w];
    const std::int64_t lo = first[b_begin], hi = first[b_end];
    for (std::int64_t c0 = lo / kWallChunk * kWallChunk; c0 < hi; c0 += kWallChunk) {
      // The plan's copy of the shape: the walls move on between passes.
      wall_contacts(plan.shape[w], uniform, uniform_wall_mass, state, p, cand.ball.data(),
                    per_material, dt, sqrt_wall_m_eff, cand.shear_N.data(), wall_chunk, w_share, c0,
                    std::max(lo, c0), std::min(hi, c0 + kWallChunk));
    }
  }
  if (received_end > first_ball) wait_for(me - 1);
  // The other sums, [received_end, end_ball), are cleared just ahead of the sweep: before block
  // b, up to the furthest ball its pairs reach and its own last ball (so the line is still in the
  // cache when the first contribution arrives, and until then the sum keeps the ball's last
  // force).
  std::uint32_t cleared = received_end;
  for (std::size_t b = b_begin; b < b_end; ++b) {
    const std::uint32_t b0 = u32(b * kBallBlock);
    const std::uint32_t b1 = u32(std::min(n, b * kBallBlock + kBallBlock));
    const std::uint32_t clear_to = std::min(end_ball, std::max(b1, reach[b + 1]));
    for (; cleared < clear_to; ++cleared) store_sum(sum[cleared], Lanes{});
    const std::uint32_t* block_partner = b >= b_cross ? sweep_partner : partner;
    for (std::int64_t k0 = block_first[b], k1 = block_first[b + 1]; k0 < k1; k0 += kChunk) {
      const std::int64_t count = std::min(kChunk, k1 - k0);
      kernel(state, owner, block_partner, material, mt, dt, sqrt_m_eff, shear, chunk, k0, count);
      take_chunk(chunk, owner, block_partner, sum, end_ball, k0, count);
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
      WallLoad load;
      take_wall_records(wall_share + nl.wall_first_slot[w], nl.walls[w].ball.data(),
                        scratch.wall_constants.data() + w * mt.size(), material, sum, first[b],
                        first[b + 1], load);
      scratch.wall_block_load[(plan.parity * walls.size() + w) * blocks + b] = load;
    }
    note(finish_balls(p, nl, near_position, sum, state, move, b0, b1));
    scratch.progress.raise(me, progress_base + b + 1);
  }
  const std::size_t slot_of_me = plan.parity * plan.slots + me;
  if (threads > 1) {
    const double end = omp_get_wtime();
    scratch.thread_seconds[slot_of_me] = end - sweep_start - waited;
    scratch.thread_end_s[slot_of_me] = end;
    scratch.thread_pairs[slot_of_me] = block_first[b_end] - block_first[b_begin];
  }
  scratch.thread_moved[slot_of_me] = moved;
  // Every thread's range is the whole one; the pass read its own copy (plan.known).
  if (me == 0) scratch.mass_range = range;
  scratch.pass_done.raise(me, plan.number);
}

// After every thread's run_pass_thread() (`threads` of them): the flags, the shares, the walls'
// loads. Returns how far the balls moved (zeros without move).
Moved finish_pass(const PassPlan& plan, std::vector<Wall>& walls, NeighborList& nl,
                  PassState& scratch, std::size_t threads) {
  if (plan.n == 0) return {};
  const std::size_t at = plan.parity * plan.slots;
  Moved moved;
  for (std::size_t t = 0; t < threads; ++t) {
    const Moved& m = scratch.thread_moved[at + t];
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
  }
  // Every ball has now written its record at t + dt (or, without move, the records still hold t).
  NearPairs& near = scratch.near;
  scratch.state_current = true;
  scratch.state_build = nl.rebuild_count();
  scratch.particles_behind = true;
  near.live = true;
  if (plan.move) {
    near.moved_m = std::sqrt(moved.since_near_m2);
    scratch.last_step_m = std::sqrt(moved.step_m2);
  }
  if (threads > 1 && !scratch.shares_fixed) {
    double* seconds = scratch.thread_seconds.data() + at;
    if (plan.previous != 0) {
      // With no barrier between passes, each thread may lag the one before it, by at most about
      // a pass over the team: the shares aim at equal speeds and at lags spread evenly within
      // that (a thread further behind counts as slower in proportion), so that the step-to-step
      // spread of the sweeps' times is taken up by the lags instead of by waits.
      constexpr double kLagGain = 0.2;
      const double* end = scratch.thread_end_s.data() + at;
      double mean = 0.0;
      for (std::size_t t = 0; t < threads; ++t) mean += seconds[t];
      const double gap =
          mean / static_cast<double>(threads) / (2.0 * static_cast<double>(threads - 1));
      for (std::size_t t = 1; t < threads; ++t) {
        const double off = end[t] - end[0] - static_cast<double>(t) * gap;
        seconds[t] = std::max(0.5 * seconds[t], seconds[t] + kLagGain * off);
      }
    }
    rebalance_shares(scratch.thread_share, {scratch.thread_pairs.data() + at, threads},
                     {seconds, threads});
  }
  const std::size_t blocks = plan.blocks;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    WallLoad total;
    const WallLoad* block_load =
        scratch.wall_block_load.data() + (plan.parity * walls.size() + w) * blocks;
    for (std::size_t b = 0; b < blocks; ++b) {
      const WallLoad& l = block_load[b];
      total.force_N += l.force_N;
      total.normal_force_sum_N += l.normal_force_sum_N;
      total.stiffness_sum_N_per_m += l.stiffness_sum_N_per_m;
      total.contacts += l.contacts;
    }
    walls[w].load = total;
  }
  return moved;
}

// The whole pass in a parallel region of its own; `move` null: forces only. Returns the largest
// squared displacement since the last build (0 without move).
double force_pass(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls, NeighborList& nl,
                  double dt, PassState& scratch, const LeapfrogSettings* move) {
  PassPlan plan;
  make_pass_plan(p, mt, walls, nl, dt, scratch, move, plan, nullptr);
  if (plan.n == 0) return 0.0;
  SpinBarrier barrier(pass_barrier_spins(scratch));
  std::size_t threads_used = 1;
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
    if (me == 0) threads_used = threads;
    run_pass_thread(plan, p, walls, nl, scratch, me, threads, &barrier);
  }
  return finish_pass(plan, walls, nl, scratch, threads_used).since_build_m2;
}

}  // namespace

void sync_particles(Particles& p, PassState& scratch) {
  if (!scratch.particles_behind) return;
  const std::size_t n = p.size();
  const BallState* state = scratch.ball_state.data();
  const BallSum* sum = scratch.ball_sum.data();
  if (scratch.state_balls != n || scratch.ball_state.size() < n || scratch.ball_sum.size() != n) {
    throw std::logic_error("sync_particles: the force pass's records do not match the particles");
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = state[i].value;
    p.position_m[i] = {r[0], r[1], r[2]};
    p.velocity_m_s[i] = {r[4], r[5], r[6]};
    p.spin_rad_s[i] = {r[8], r[9], r[10]};
    p.force_N[i] = sum[i].force_N;
    p.torque_N_m[i] = sum[i].torque_N_m;
  }
  scratch.particles_behind = false;
}

void compute_contact_forces(const EngineState& e) {
  force_pass(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, nullptr);
  e.pass.near.put_back(e.neighbors);
  sync_particles(e.particles, e.pass);
}

double compute_forces_and_integrate(const EngineState& e) {
  const LeapfrogSettings move{e.dt_s, e.gravity_m_s2, e.materials.damping().local_alpha};
  return std::sqrt(
      force_pass(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, &move));
}

std::int64_t integrate_steps(const EngineState& e, std::int64_t max_steps, const StepHooks& hooks) {
  Particles& p = e.particles;
  const MaterialTable& mt = e.materials;
  std::vector<Wall>& walls = e.walls;
  NeighborList& nl = e.neighbors;
  PassState& scratch = e.pass;
  const double dt = e.dt_s;
  const std::function<bool(double)>& may_step = hooks.may_step;
  const std::function<void()>& advanced = hooks.advanced;
  const std::function<void(double)>& finished = hooks.finished;
  const LeapfrogSettings move{dt, e.gravity_m_s2, mt.damping().local_alpha};
  PassPlan plans[2];  // the pass under way and the next; a pass's plan is plans[k % 2]
  // May a pass be made, on what `finished` has reported so far?
  const auto may_go = [&] { return may_step(0.0) && pass_ready_in_team(p, nl, scratch); };
  if (max_steps <= 0 || !may_go()) return 0;
  make_pass_plan(p, mt, walls, nl, dt, scratch, &move, plans[0], nullptr);
  const std::uint32_t spins = plans[0].spins;
  std::exception_ptr failure;
  std::uint64_t last = 0;      // the last pass made (k)
  std::uint64_t reported = 0;  // passes 0 .. reported - 1 are finished and reported
  std::size_t team = 1;
  // Thread 0 decides, sets each pass up and takes its totals. There is no barrier between passes:
  // a thread starts pass k + 1 as soon as the threads it depends on are far enough (see
  // run_pass_thread), so that one thread's slower step is taken up by the lag of the next instead
  // of by a wait. Thread 0, once its own pass k is done, waits for every thread to have finished
  // pass k - 1 (so no thread falls more than about a pass behind, and two plans suffice), reports
  // that pass, calls advanced() for pass k and plans pass k + 1, then raises `plan_ready` with
  // 2 (k + 1), plus 1 to stop. Whether pass k + 1 may be made depends on how far the balls have
  // moved by the end of pass k, which thread 0 knows only up to pass k - 1: it looks a step
  // ahead, by twice the largest step of a ball in pass k - 1, and checks afterwards that the
  // trigger would have let the pass go (PassState::lookahead_misses). Where the look-ahead
  // reaches a trigger, it waits for pass k instead and decides on what that pass left, so that
  // the region ends only where a step must rebuild or sort. Nothing may leave the
  // region by an exception: thread 0 catches, stops the loop, and the error is thrown after it.
  SpinFlags plan_ready;
  plan_ready.ensure(1);
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
    for (std::uint64_t k = 0;; ++k) {
      const PassPlan& plan = plans[k % 2];
      run_pass_thread(plan, p, walls, nl, scratch, me, threads, nullptr);
      bool stop = false;
      if (me == 0) {
        try {
          // Waits for every thread to finish pass j and reports it.
          const auto report = [&](std::uint64_t j) {
            const PassPlan& done = plans[j % 2];
            for (std::size_t t = 1; t < threads; ++t) scratch.pass_done.wait(t, done.number, spins);
            const Moved moved = finish_pass(done, walls, nl, scratch, threads);
            reported = j + 1;  // finished or not, if the call throws
            finished(std::sqrt(moved.since_build_m2));
          };
          if (k > reported) {
            report(k - 1);
            // Pass k went ahead on the look-ahead: would the trigger, now known, have let it?
            if (!may_go()) {
              ++scratch.lookahead_misses;
              stop = true;
            }
          }
          advanced();
          stop = stop || static_cast<std::int64_t>(k) + 1 >= max_steps;
          if (!stop) {
            const double ahead_m = 2.0 * scratch.last_step_m;
            if (!may_step(ahead_m) || !pass_ready_in_team(p, nl, scratch, ahead_m, true)) {
              // Too near a trigger to look ahead: wait for pass k, and decide on what it left.
              report(k);
              stop = !may_go();
            }
          }
          if (!stop) {
            make_pass_plan(p, mt, walls, nl, dt, scratch, &move, plans[(k + 1) % 2], &plan);
          }
        } catch (...) {
          failure = std::current_exception();
          stop = true;
        }
        if (stop) {
          last = k;
          team = threads;
        }
        plan_ready.raise(0, 2 * (k + 1) + (stop ? 1 : 0));
      } else {
        // A later value means thread 0 went on to pass k + 1, so did not stop here.
        stop = plan_ready.wait(0, 2 * (k + 1), spins) == 2 * (k + 1) + 1;
      }
      if (stop) break;
    }
  }
  // The last pass, finished by every thread now, unless it was reported already.
  if (reported <= last) {
    const Moved moved = finish_pass(plans[last % 2], walls, nl, scratch, team);
    if (!failure) finished(std::sqrt(moved.since_build_m2));
  }
  if (failure) std::rethrow_exception(failure);
  return static_cast<std::int64_t>(last) + 1;
}

}  // namespace dem::pass
