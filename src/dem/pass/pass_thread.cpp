// One thread's part of a force pass (run_pass_thread), in its phases: the copy of the balls where
// the records are stale, the wait for the pass before, the crossing pairs, the wall contacts, the
// sweep and the thread's totals. Why the crossing pairs are taken first, from copies, and which
// flags a thread waits for: docs/ARCHITECTURE.md, "The force pass". Where runs are shorter than
// the pairs' reach, the crossing pairs of two threads reach the same balls: the later thread then
// takes its turn after the earlier one (a chain of flags).
#include "dem/pass/pass_thread.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dem/memory_items.hpp"
#include "dem/pass/ball_moves.hpp"
#include "dem/pass/lane_records.hpp"
#include "dem/pass/near_pairs.hpp"
#include "dem/pass/pair_kernel.hpp"
#include "dem/pass/wall_kernel.hpp"

// See lanes.hpp: lane packs passed by value between inline functions of this file only.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem::pass {

namespace {

using Moved = PassDisplacement;

std::uint32_t u32(std::size_t v) {
  return static_cast<std::uint32_t>(v);
}

// Thread `me`'s place in a pass: its run of blocks and balls, what its kernels take, its scratch
// chunks and its clock.
struct ThreadRun {
  std::size_t me = 0, threads = 1;
  std::size_t b_begin = 0, b_end = 0;
  // From this block on, the sweep reads the partners through sweep_partner (the crossing pairs'
  // partners as their copies).
  std::size_t b_cross = 0;
  std::uint32_t first_ball = 0, end_ball = 0;
  // How far the pairs of earlier runs reach (block_reach[0] is 0), and those up to this run's end.
  std::uint32_t reach_before = 0, reach_after = 0;
  // This run's balls [first_ball, received_end) have had earlier threads' crossing pairs.
  std::uint32_t received_end = 0;
  MassRange range;  // over all the balls
  PairKernel kernel = nullptr;
  double sqrt_m_eff = 0.0;
  bool uniform_wall_mass = false;
  double sqrt_wall_m_eff = 0.0;
  PairChunk* chunk = nullptr;
  WallChunk* wall_chunk = nullptr;
  double sweep_start = 0.0;  // omp_get_wtime() at the start, with more than one thread
  double waited = 0.0;       // seconds spent waiting on other threads since
};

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

// The balls at time t, in the records the pair kernel reads (the sweep then moves them), unless
// the records are current already; returns the range of the masses over all balls. Each thread
// copies a fixed part, and all take the range from every part (min and max give the same result
// in any order).
MassRange copy_balls_if_stale(const PassPlan& plan, const Particles& p, PassState& scratch,
                              std::size_t me, std::size_t threads, SpinBarrier* barrier) {
  MassRange range = plan.known;
  if (plan.records_current) return range;
  const std::size_t n = plan.n, blocks = plan.blocks;
  const std::size_t b0 = blocks * me / threads, b1 = blocks * (me + 1) / threads;
  snapshot_balls(p, scratch.ball_state.data(), scratch.ball_material.data(),
                 std::min(n, b0 * kBallBlock), std::min(n, b1 * kBallBlock), range);
  scratch.thread_mass_range[me] = range;
  barrier->wait(u32(threads));
  for (std::size_t t = 0; t < threads; ++t) {
    const MassRange& r = scratch.thread_mass_range[t];
    range = {std::min(range.inv_lo, r.inv_lo), std::max(range.inv_hi, r.inv_hi),
             std::min(range.lo, r.lo), std::max(range.hi, r.hi)};
  }
  return range;
}

// Thread `me`'s run of blocks, its kernels for the masses' `range` and its scratch chunks.
ThreadRun locate_run(const PassPlan& plan, PassState& scratch, std::size_t me, std::size_t threads,
                     const MassRange& range) {
  const std::size_t n = plan.n, blocks = plan.blocks;
  const std::uint32_t* block_first = scratch.near.block_first.data();
  const std::uint32_t* reach = scratch.near.block_reach.data();
  ThreadRun run;
  run.me = me;
  run.threads = threads;
  run.range = range;
  const bool uniform_mass = range.inv_lo == range.inv_hi;
  run.sqrt_m_eff = std::sqrt(1.0 / (range.inv_lo + range.inv_lo));
  run.uniform_wall_mass = range.lo == range.hi;
  run.sqrt_wall_m_eff = std::sqrt(range.lo);
  run.kernel = pair_kernel(plan.model, plan.rolling, plan.uniform, uniform_mass);
  run.b_begin = run_start(plan.share, block_first, blocks, me, threads);
  run.b_end = run_start(plan.share, block_first, blocks, me + 1, threads);
  run.b_cross = run.b_end;
  double* base = scratch.pair_pack.data() + me * kScratchDoubles;
  base += (8 - reinterpret_cast<std::uintptr_t>(base) / sizeof(double) % 8) % 8;
  run.chunk = reinterpret_cast<PairChunk*>(base);
  run.wall_chunk = reinterpret_cast<WallChunk*>(base + sizeof(PairChunk) / sizeof(double));
  run.first_ball = u32(std::min(n, run.b_begin * kBallBlock));
  run.end_ball = u32(std::min(n, run.b_end * kBallBlock));
  run.reach_before = reach[run.b_begin];
  run.reach_after = reach[run.b_end];
  run.received_end = std::clamp(run.reach_before, run.first_ball, run.end_ball);
  return run;
}

// Waits until thread `thread` has summed its crossing pairs of this pass.
void wait_for_crossing(const PassPlan& plan, const PassState& scratch, ThreadRun& run,
                       std::size_t thread) {
  const double t0 = omp_get_wtime();
  scratch.crossing_done.wait(thread, plan.number, plan.spins);
  run.waited += omp_get_wtime() - t0;
}

// The pass before may still be under way in other threads (integrate_steps). A thread takes its
// turn after the earlier threads' crossing pairs of this pass, so after their whole pass before;
// and before it touches a ball that a later thread had in the pass before (in its run or as the
// partner of a crossing pair), that thread's sweep must have passed the ball. Both ways, what a
// thread writes in this pass is then no longer read by the pass before.
void wait_for_pass_before(const PassPlan& plan, const PassState& scratch, ThreadRun& run) {
  const std::size_t n = plan.n, blocks = plan.blocks;
  const std::size_t me = run.me, threads = run.threads, b_end = run.b_end;
  const std::uint32_t* block_first = scratch.near.block_first.data();
  const std::uint32_t* reach = scratch.near.block_reach.data();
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
  run.waited += omp_get_wtime() - t0;
}

// Which pairs of the run's last blocks (from b_cross on) cross and which balls they reach change
// only with the near pairs and the run, which mostly stays from pass to pass: the scan for them
// is kept (in the thread's crossing zone, and the reached balls in reached_ball from the thread's
// first slot on) and made again only where it no longer holds. It also writes the partners as
// the sweep reads them (the zone's sweep_partner: a crossing pair's partner as its copy, from
// `slot` on). The zone is only the thread's own, so a kept scan stays valid whatever other
// threads' runs did in between.
const CrossingLayout& scan_crossing_pairs(const PassPlan& plan, PassState& scratch,
                                          const ThreadRun& run, std::uint32_t slot) {
  const NearPairs& near = scratch.near;
  const std::uint32_t* partner = near.partner.data();
  const std::uint32_t* block_first = near.block_first.data();
  const std::uint32_t end_ball = run.end_ball;
  CrossingLayout& layout = scratch.crossing_layout[run.me];
  if (layout.sorts == near.sorts && layout.b_begin == run.b_begin && layout.b_end == run.b_end &&
      layout.slot == slot) {
    return layout;
  }
  CrossingZone& zone = scratch.crossing_zone[run.me];
  const std::uint32_t zone_begin = block_first[run.b_cross];
  const std::size_t zone_pairs = block_first[run.b_end] - zone_begin;
  resize_with_room(zone.sweep_partner, zone_pairs);
  resize_with_room(zone.crossing_pair, zone_pairs);
  std::uint32_t* sweep_partner = zone.sweep_partner.data();
  std::uint32_t* crossing = zone.crossing_pair.data();
  std::uint32_t* reached = scratch.reached_ball.data() + run.me * plan.copy_width;
  // Marks of the reached balls (one spare, written by the pairs that do not cross), the pairs
  // scanned without a branch on whether they cross (about half do).
  std::uint8_t* mark = scratch.reach_mark.data() + run.me * (plan.copy_width + 1);
  const std::uint32_t width = run.reach_after > end_ball ? run.reach_after - end_ball : 0;
  std::fill(mark, mark + width + 1, std::uint8_t{0});
  std::uint32_t count = 0;
  for (std::uint32_t k = zone_begin; k < block_first[run.b_end]; ++k) {
    const std::uint32_t j = partner[k];
    const bool crosses = j >= end_ball;
    sweep_partner[k - zone_begin] = crosses ? slot + (j - end_ball) : j;
    mark[crosses ? j - end_ball : width] = 1;
    crossing[count] = k;
    count += crosses;
  }
  std::uint32_t copies = 0;
  for (std::uint32_t c = 0; c < width; ++c) {
    reached[copies] = c;
    copies += mark[c];
  }
  layout = CrossingLayout{near.sorts, run.b_begin, run.b_end, slot, count, copies};
  return layout;
}

// The crossing pairs evaluated from the copies, in gathered chunks, and their partners' halves
// added to the partners' sums (cleared first where no earlier thread's pairs reached them).
void sum_crossing_pairs(const PassPlan& plan, PassState& scratch, const ThreadRun& run,
                        const CrossingLayout& layout, std::uint32_t slot) {
  NearPairs& near = scratch.near;
  const Vec3* shear = near.shear.data();
  const Vec3* rolling = near.rolling.data();
  BallSum* sum = scratch.ball_sum.data();
  const std::uint32_t* owner = near.owner.data();
  const std::uint32_t* partner = near.partner.data();
  std::uint16_t* material = scratch.ball_material.data();
  BallState* state = scratch.ball_state.data();
  const CrossingZone& zone = scratch.crossing_zone[run.me];
  const std::uint32_t* sweep_partner = zone.sweep_partner.data();
  const std::uint32_t* crossing = zone.crossing_pair.data();
  const std::uint32_t zone_begin = near.block_first[run.b_cross];
  const std::uint32_t* reached = scratch.reached_ball.data() + run.me * plan.copy_width;
  const std::uint32_t end_ball = run.end_ball;
  for (std::uint32_t r = 0; r < layout.copies; ++r) {
    const std::uint32_t c = reached[r];
    state[slot + c] = state[end_ball + c];
    material[slot + c] = material[end_ball + c];
  }
  for (std::uint32_t j = std::max(end_ball, run.reach_before); j < run.reach_after; ++j) {
    store_sum(sum[j], Lanes{});  // not yet reached by an earlier thread's crossing pairs
  }
  std::uint32_t gathered_owner[kChunk], gathered_slot[kChunk], gathered_partner[kChunk];
  // The kernel's new histories land here, unused.
  Vec3 gathered_shear[kChunk], gathered_rolling[kChunk];
  for (std::uint32_t c0 = 0; c0 < layout.pairs; c0 += kChunk) {
    const std::uint32_t count = std::min<std::uint32_t>(kChunk, layout.pairs - c0);
    for (std::uint32_t c = 0; c < count; ++c) {
      const std::uint32_t k = crossing[c0 + c];
      gathered_owner[c] = owner[k];
      gathered_slot[c] = sweep_partner[k - zone_begin];
      gathered_partner[c] = partner[k];
      gathered_shear[c] = shear[k];
      if (plan.rolling) gathered_rolling[c] = rolling[k];
    }
    run.kernel(state, gathered_owner, gathered_slot, material, *plan.mt, plan.dt, run.sqrt_m_eff,
               gathered_shear, gathered_rolling, run.chunk, 0, count);
    take_crossing(run.chunk, gathered_partner, sum, count, plan.rolling);
  }
}

// The crossing pairs of a thread that is not the last: copies of the balls they reach, their
// partners' halves summed, then the thread's flag raised.
void take_crossing_pairs(const PassPlan& plan, PassState& scratch, ThreadRun& run) {
  const std::uint32_t* reach = scratch.near.block_reach.data();
  if (run.reach_before > run.end_ball) {
    wait_for_crossing(plan, scratch, run, run.me - 1);  // earlier crossing pairs reach past us
  }
  const std::uint32_t slot = u32(plan.n + run.me * plan.copy_width);  // of ball end_ball's copy
  while (run.b_cross > run.b_begin && reach[run.b_cross] > run.end_ball) --run.b_cross;
  const CrossingLayout& layout = scan_crossing_pairs(plan, scratch, run, slot);
  sum_crossing_pairs(plan, scratch, run, layout, slot);
  scratch.crossing_done.raise(run.me, plan.number);
}

// The ball-wall contacts of this run's balls, all at time t (none has moved yet), into their
// records: a wall's candidates of the whole run in full chunks, since a block holds only a few
// of them.
void find_wall_contacts(const PassPlan& plan, const Particles& p, const std::vector<Wall>& walls,
                        NeighborList& nl, PassState& scratch, const ThreadRun& run) {
  const MaterialTable& mt = *plan.mt;
  const std::size_t blocks = plan.blocks;
  WallShare* wall_share = scratch.wall_share.data();
  const BallState* state = scratch.ball_state.data();
  const WallKernelChoice kernel{plan.model, plan.rolling, plan.uniform, run.uniform_wall_mass};
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
    WallCandidates& cand = nl.walls[w];
    const PairConstants* per_material = scratch.wall_constants.data() + w * mt.size();
    WallShare* w_share = wall_share + nl.wall_first_slot[w];
    const std::int64_t lo = first[run.b_begin], hi = first[run.b_end];
    for (std::int64_t c0 = lo / kWallChunk * kWallChunk; c0 < hi; c0 += kWallChunk) {
      // The plan's copy of the shape: the walls move on between passes.
      wall_contacts(plan.shape[w], kernel, state, p, cand.ball.data(), per_material, plan.dt,
                    run.sqrt_wall_m_eff, plan.wall_spin[w], cand.shear_N.data(),
                    cand.rolling_N_m.data(), run.wall_chunk, w_share, c0, std::max(lo, c0),
                    std::min(hi, c0 + kWallChunk));
    }
  }
}

// The sweep over the run's blocks: for each, its near pairs added to their balls' sums, its
// balls' wall records, then its balls' steps. The sums [received_end, end_ball) are cleared just
// ahead of the sweep: before block b, up to the furthest ball its pairs reach and its own last
// ball (so the line is still in the cache when the first contribution arrives, and until then the
// sum keeps the ball's last force). Returns how far the run's balls moved.
Moved sweep_blocks(const PassPlan& plan, const Particles& p, const std::vector<Wall>& walls,
                   const NeighborList& nl, PassState& scratch, const ThreadRun& run) {
  const std::size_t n = plan.n, blocks = plan.blocks;
  const MaterialTable& mt = *plan.mt;
  const double dt = plan.dt;
  const bool rolling = plan.rolling;
  NearPairs& near = scratch.near;
  Vec3* shear = near.shear.data();  // the near pairs' histories, live from this pass on
  Vec3* rolling_history = near.rolling.data();
  BallSum* sum = scratch.ball_sum.data();
  const std::uint32_t* owner = near.owner.data();
  const std::uint32_t* partner = near.partner.data();
  const std::uint32_t* block_first = near.block_first.data();
  const std::uint32_t* reach = near.block_reach.data();
  const Vec3* near_position = near.position_m.data();
  std::uint16_t* material = scratch.ball_material.data();
  WallShare* wall_share = scratch.wall_share.data();
  BallState* state = scratch.ball_state.data();
  // The zone's partners as the sweep reads them, indexed as the near pairs are (from the zone's
  // first pair on; the address is formed as an integer, since the zone's first pair is not the
  // array's first).
  const std::uint32_t* sweep_partner =
      run.b_cross < run.b_end
          ? reinterpret_cast<const std::uint32_t*>(
                reinterpret_cast<std::uintptr_t>(
                    scratch.crossing_zone[run.me].sweep_partner.data()) -
                std::uintptr_t{block_first[run.b_cross]} * sizeof(std::uint32_t))
          : partner;
  const LeapfrogSettings* move = plan.move;
  const PairKernel kernel = run.kernel;
  const double sqrt_m_eff = run.sqrt_m_eff;
  PairChunk* chunk = run.chunk;
  const std::size_t me = run.me, b_begin = run.b_begin, b_end = run.b_end, b_cross = run.b_cross;
  const std::uint32_t end_ball = run.end_ball;
  const std::uint64_t progress_base = plan.number << 32;
  const std::int64_t prefetch_pairs = plan.prefetch ? kPrefetchPairs : 0;
  const std::int64_t pairs_end = block_first[blocks];
  Moved moved;
  std::uint32_t cleared = run.received_end;
  for (std::size_t b = b_begin; b < b_end; ++b) {
    const std::uint32_t b0 = u32(b * kBallBlock);
    const std::uint32_t b1 = u32(std::min(n, b * kBallBlock + kBallBlock));
    const std::uint32_t clear_to = std::min(end_ball, std::max(b1, reach[b + 1]));
    for (; cleared < clear_to; ++cleared) store_sum(sum[cleared], Lanes{});
    const std::uint32_t* block_partner = b >= b_cross ? sweep_partner : partner;
    for (std::int64_t k0 = block_first[b], k1 = block_first[b + 1]; k0 < k1; k0 += kChunk) {
      const std::int64_t count = std::min(kChunk, k1 - k0);
      // The next chunk's partners, as the list has them (a crossing pair's copy is read instead,
      // so its prefetch is wasted); prefetching changes no value.
      for (std::int64_t k = k0 + count; k < std::min(k0 + count + prefetch_pairs, pairs_end); ++k) {
        const BallState* record = &state[partner[k]];
        __builtin_prefetch(record);
        __builtin_prefetch(reinterpret_cast<const char*>(record) + 64);
        __builtin_prefetch(&sum[partner[k]], 1);
      }
      kernel(state, owner, block_partner, material, mt, dt, sqrt_m_eff, shear, rolling_history,
             chunk, k0, count);
      take_chunk(chunk, owner, block_partner, sum, end_ball, k0, count, rolling);
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
      WallLoad load;
      take_wall_records(wall_share + nl.wall_first_slot[w], nl.walls[w].ball.data(), sum, first[b],
                        first[b + 1], load);
      scratch.wall_block_load[(plan.parity * walls.size() + w) * blocks + b] = load;
    }
    const Moved m = finish_balls(p, nl, near_position, sum, state, move, b0, b1);
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
    scratch.progress.raise(me, progress_base + b + 1);
  }
  return moved;
}

// The thread's share of the pass's totals (its sweep's time, pairs and displacements), for
// finish_pass, and its flag that it has finished the pass.
void record_thread_totals(const PassPlan& plan, PassState& scratch, const ThreadRun& run,
                          const Moved& moved) {
  const std::uint32_t* block_first = scratch.near.block_first.data();
  const std::size_t slot_of_me = plan.parity * plan.slots + run.me;
  if (run.threads > 1) {
    const double end = omp_get_wtime();
    scratch.thread_seconds[slot_of_me] = end - run.sweep_start - run.waited;
    scratch.thread_end_s[slot_of_me] = end;
    scratch.thread_pairs[slot_of_me] = block_first[run.b_end] - block_first[run.b_begin];
  }
  scratch.thread_moved[slot_of_me] = moved;
  // Every thread's range is the whole one; the pass read its own copy (plan.known).
  if (run.me == 0) scratch.mass_range = run.range;
  scratch.pass_done.raise(run.me, plan.number);
}

}  // namespace

void run_pass_thread(const PassPlan& plan, Particles& p, std::vector<Wall>& walls, NeighborList& nl,
                     PassState& scratch, std::size_t me, std::size_t threads,
                     SpinBarrier* barrier) {
  if (plan.n == 0) return;
  const MassRange range = copy_balls_if_stale(plan, p, scratch, me, threads, barrier);
  ThreadRun run = locate_run(plan, scratch, me, threads, range);
  run.sweep_start = threads > 1 ? omp_get_wtime() : 0.0;
  scratch.progress.raise(me, (plan.number << 32) + run.b_begin);
  if (plan.previous != 0 && threads > 1) wait_for_pass_before(plan, scratch, run);
  if (me + 1 < threads) take_crossing_pairs(plan, scratch, run);
  find_wall_contacts(plan, p, walls, nl, scratch, run);
  if (run.received_end > run.first_ball) wait_for_crossing(plan, scratch, run, me - 1);
  const Moved moved = sweep_blocks(plan, p, walls, nl, scratch, run);
  record_thread_totals(plan, scratch, run, moved);
}

}  // namespace dem::pass
