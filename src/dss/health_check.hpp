// The checks that stop a run gone wrong before it writes nonsense: a non-finite ball, a ball that
// left the apparatus, a contact overlapping by more than half a radius.
#pragma once

#include "dem/simulation.hpp"
#include "dss/sample.hpp"

namespace dss {

// Throws SimulationFailure naming the stage, the step, the ball or contact and a likely fix.
void check_health(const dem::Simulation& sim, Stage stage);

}  // namespace dss
