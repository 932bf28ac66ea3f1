// One thread's part of a force pass: its crossing pairs, its run's wall contacts and its sweep
// over its blocks (docs/ARCHITECTURE.md, "The force pass").
#pragma once

#include <cstddef>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/pass/pass_plan.hpp"
#include "dem/pass/pass_state.hpp"
#include "dem/pass/spin_barrier.hpp"
#include "dem/walls.hpp"

namespace dem::pass {

// Thread `me` of `threads` (every thread of the region calls it, with the same `barrier`): its
// crossing pairs, its run's walls and its sweep. The barrier is needed only where the plan's
// records are not current (each thread then copies a part of the balls first); a run of passes
// (integrate_steps) has only passes whose records are current (next_pass_ready_in_team), and
// passes none.
void run_pass_thread(const PassPlan& plan, Particles& p, std::vector<Wall>& walls, NeighborList& nl,
                     PassState& scratch, std::size_t me, std::size_t threads, SpinBarrier* barrier);

}  // namespace dem::pass
