// The totals of a force pass, once every thread has finished it: how far the balls moved, the
// threads' new shares, the walls' loads (docs/ARCHITECTURE.md, "The force pass").
#pragma once

#include <cstddef>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/pass/pass_plan.hpp"
#include "dem/pass/pass_state.hpp"
#include "dem/walls.hpp"

namespace dem::pass {

// After every thread's run_pass_thread() (`threads` of them): the state's flags, the shares, the
// walls' loads. Returns how far the balls moved (zeros without move).
PassDisplacement finish_pass(const PassPlan& plan, std::vector<Wall>& walls, NeighborList& nl,
                             PassState& scratch, std::size_t threads);

}  // namespace dem::pass
