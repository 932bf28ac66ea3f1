// The set-up of a force pass by one thread (make_pass_plan), and the tests of whether a pass may
// be set up inside a parallel region (docs/ARCHITECTURE.md, "The force pass").
#include "dem/pass/pass_plan.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "dem/pass/near_pairs.hpp"

namespace dem::pass {

namespace {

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

// The records are still those the last pass left (each ball's state written as it moved),
// unless the balls were reordered or touched since.
bool records_current(std::size_t n, const NeighborList& nl, const PassState& scratch) {
  return scratch.state_current && scratch.state_build == nl.rebuild_count() &&
         scratch.state_balls == n;
}

// There are balls, and a neighbour list built for them.
bool has_list(const Particles& p, const NeighborList& nl) {
  const std::size_t n = p.size();
  return n != 0 && nl.offset.size() == n + 1;
}

// The parts of the plan that every pass sets, balls or not: its inputs, shares and walls.
void start_plan(const MaterialTable& mt, const std::vector<Wall>& walls, const PassState& scratch,
                double dt, const LeapfrogSettings* move, PassPlan& plan, const PassPlan* previous) {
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
  plan.wall_spin.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    plan.shape[w] = walls[w].shape;
    plan.wall_spin[w] = walls[w].angular_velocity_rad_s();
  }
  plan.model = mt.model();
  plan.rolling = previous ? previous->rolling : false;
}

// Sorts the near pairs out afresh where the balls may have closed the margin since the last sort
// (or the list or balls changed).
void sort_near_pairs_if_stale(const Particles& p, NeighborList& nl, PassState& scratch,
                              const PassPlan& plan) {
  NearPairs& near = scratch.near;
  if (near.valid_for(nl, kBallBlock)) return;
  // The sort reads the positions from the records while they are the balls' state (the particle
  // arrays lag them, and copying all of them back first would cost more than it saves).
  const double margin_m = scratch.near_margin_of_skin * nl.skin_m();
  if (plan.records_current) {
    const double* record = scratch.ball_state.data()->value;
    constexpr std::size_t kStride = sizeof(BallState) / sizeof(double);
    near.sort_out(BallPositions{record, kStride, record + 3, kStride}, plan.n, nl, kBallBlock,
                  margin_m);
  } else {
    near.sort_out(p, nl, kBallBlock, margin_m);
  }
}

// Ball-wall constants depend on the wall and the ball's material only: one per wall and material.
// Returns whether any of them resists rolling.
bool make_wall_constants(const MaterialTable& mt, const std::vector<Wall>& walls,
                         PassState& scratch) {
  scratch.wall_constants.resize(walls.size() * mt.size());
  bool rolling = false;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Material wall = walls[w].contact_material();
    for (std::uint16_t m = 0; m < mt.size(); ++m) {
      const PairConstants c = mt.wall_pair(m, wall);
      scratch.wall_constants[w * mt.size() + m] = c;
      rolling = rolling || c.rolling_mu > 0.0;
    }
  }
  return rolling;
}

// A pass with rolling resistance where the list keeps no rolling histories, or one without where
// it keeps them: the list gains zero histories (or drops them), with the near pairs' histories put
// back first and the near pairs sorted out again (their copies then hold the rolling ones too).
void match_rolling_history(bool rolling, NeighborList& nl, PassState& scratch) {
  if (rolling == nl.keeps_rolling_history()) return;
  scratch.near.put_back(nl);
  nl.set_rolling_history(rolling);
  scratch.near.current = false;
}

// The balls' records (and each thread's slots for its copies after them), the per-pair and
// per-thread arrays and flags, for `max_threads` threads; and the pass's number.
void size_pass_arrays(PassState& scratch, PassPlan& plan, std::size_t max_threads) {
  const std::size_t n = plan.n;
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
  // The crossing zones serve the runs of all threads but the last, each thread sizing its own (a
  // team of one leaves them empty). Never fewer: a kept scan (crossing_layout) holds for its zone.
  if (scratch.crossing_zone.size() < max_threads) scratch.crossing_zone.resize(max_threads);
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
}

}  // namespace

// The default while each thread has a core of its own, a handful of spins where the team has more
// threads than the processors it may run on (a waiting thread would otherwise spin through the
// time slice of the thread it waits for). The processors are counted once: omp_get_num_procs()
// asks the kernel for the thread's affinity on every call, a system call that a pass per step
// cannot afford.
std::uint32_t pass_barrier_spins(PassState& scratch) {
  if (scratch.processors == 0) scratch.processors = omp_get_num_procs();
  return omp_get_max_threads() > scratch.processors ? 16 : SpinBarrier::kDefaultSpinsBeforeYield;
}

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
  // The block edge nearest the target: always the one at or past it would give the earlier
  // thread up to a block more than its share, half a block on average, and the shares, which
  // follow the threads' speeds (pairs per second), do not make up for it.
  if (lo > 0 && target - block_first[lo - 1] < block_first[lo] - target) --lo;
  return lo;
}

bool pass_ready_in_team(const Particles& p, const NeighborList& nl, const PassState& scratch) {
  return has_list(p, nl) && records_current(p.size(), nl, scratch) &&
         scratch.near.valid_for(nl, kBallBlock, 0.0);
}

bool next_pass_ready_in_team(const Particles& p, const NeighborList& nl, const PassState& scratch,
                             double ahead_m) {
  return has_list(p, nl) && scratch.near.valid_for(nl, kBallBlock, ahead_m);
}

void make_pass_plan(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                    NeighborList& nl, double dt, PassState& scratch, const LeapfrogSettings* move,
                    PassPlan& plan, const PassPlan* previous) {
  start_plan(mt, walls, scratch, dt, move, plan, previous);
  if (!has_list(p, nl)) {
    for (Wall& w : walls) w.load = WallLoad{};
    return;
  }
  const std::size_t n = p.size();
  const std::size_t blocks = (n + kBallBlock - 1) / kBallBlock;
  plan.n = n;
  plan.blocks = blocks;
  plan.prefetch = n * (sizeof(BallState) + sizeof(BallSum)) > kPrefetchAboveBytes;
  if (scratch.layout_build != nl.rebuild_count() || scratch.layout_partner != nl.partner.data() ||
      scratch.wall_block_first.size() != nl.walls.size() * (blocks + 1)) {
    make_block_layout(nl, n, scratch);
  }
  plan.records_current = previous != nullptr || records_current(n, nl, scratch);
  if (!plan.records_current && scratch.particles_behind) {
    throw std::logic_error("force pass: the particles lag records that are no longer current");
  }
  // Made once per pass, or once per run of passes (its materials and walls' stiffnesses stay; the
  // pass before reads them).
  if (!previous) {
    plan.rolling = make_wall_constants(mt, walls, scratch) || mt.rolling();
    match_rolling_history(plan.rolling, nl, scratch);
  }
  sort_near_pairs_if_stale(p, nl, scratch, plan);
  plan.copy_width = scratch.near.reach_past_block;
  scratch.wall_share.resize(nl.wall_slot.size());
  // Every block's entry is written by its thread in each pass (two passes' worth).
  scratch.wall_block_load.resize(2 * walls.size() * blocks);
  plan.uniform = mt.size() == 1;
  // The sums hold the last pass's forces; the sweep clears each one before it first adds to it.
  if (scratch.ball_sum.size() != n) scratch.ball_sum.assign(n, BallSum{});
  // A run of passes keeps the first one's thread count (nothing may be reallocated under the pass
  // before).
  size_pass_arrays(scratch, plan,
                   previous ? previous->slots : static_cast<std::size_t>(omp_get_max_threads()));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  plan.known = plan.records_current ? scratch.mass_range : MassRange{kInf, -kInf, kInf, -kInf};
}

}  // namespace dem::pass
