#include "dem/pass/pass_totals.hpp"

#include <algorithm>
#include <cmath>

#include "dem/pass/near_pairs.hpp"
#include "dem/pass/thread_balance.hpp"

namespace dem::pass {

namespace {

using Moved = PassDisplacement;

// The largest displacements of the team's balls, from each thread's.
Moved team_displacement(const PassState& scratch, std::size_t at, std::size_t threads) {
  Moved moved;
  for (std::size_t t = 0; t < threads; ++t) {
    const Moved& m = scratch.thread_moved[at + t];
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
  }
  return moved;
}

// Moves the threads' shares toward their speeds in this pass (thread_balance.hpp).
void rebalance(const PassPlan& plan, PassState& scratch, std::size_t at, std::size_t threads) {
  double* seconds = scratch.thread_seconds.data() + at;
  if (plan.previous != 0) {
    // With no barrier between passes, each thread may lag the one before it, by at most about a
    // pass over the team: the shares aim at equal speeds and at lags spread evenly within that (a
    // thread further behind counts as slower in proportion), so that the step-to-step spread of
    // the sweeps' times is taken up by the lags instead of by waits.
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

// Each wall's load: the sum of its blocks' loads, in block order.
void sum_wall_loads(const PassPlan& plan, const PassState& scratch, std::vector<Wall>& walls) {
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
}

}  // namespace

Moved finish_pass(const PassPlan& plan, std::vector<Wall>& walls, NeighborList& nl,
                  PassState& scratch, std::size_t threads) {
  if (plan.n == 0) return {};
  const std::size_t at = plan.parity * plan.slots;
  const Moved moved = team_displacement(scratch, at, threads);
  // Every ball has now written its record at t + dt (or, without move, the records still hold t).
  NearPairs& near = scratch.near;
  scratch.state_current = true;
  scratch.state_build = nl.rebuild_count();
  scratch.particles_behind = true;
  near.go_live(nl);
  if (plan.move) {
    near.moved_m = std::sqrt(moved.since_near_m2);
    scratch.last_step_m = std::sqrt(moved.step_m2);
  }
  if (threads > 1 && !scratch.shares_fixed) rebalance(plan, scratch, at, threads);
  sum_wall_loads(plan, scratch, walls);
  return moved;
}

}  // namespace dem::pass
