// The last part of the force pass's sweep (pass_thread.cpp): the balls whose sums are complete take
// their leapfrog step from their records and write the records back for the next pass.
#pragma once

#include <cstdint>

#include "dem/leapfrog.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/pass/pass_state.hpp"
#include "dem/vec3.hpp"

namespace dem::pass {

// Balls [begin, end) whose sums are complete (each stays as the ball's force and torque): with
// `move`, each takes its leapfrog step from its record and writes the record back; eight balls at
// a time on SIMD lanes (the same formulas as one at a time, leapfrog.hpp), the rest one by one.
// Returns the largest squared displacements since the last build, since the near pairs were
// sorted out and in this step.
PassDisplacement finish_balls(const Particles& p, const NeighborList& nl, const Vec3* near_position,
                              const BallSum* sum, BallState* state, const LeapfrogSettings* move,
                              std::uint32_t begin, std::uint32_t end);

}  // namespace dem::pass
