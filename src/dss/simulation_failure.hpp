// SimulationFailure: a run that stopped early (instability, escaped balls, a servo that lost the
// specimen, ...); its message names the stage, the step, the cause and a likely fix.
#pragma once

#include <stdexcept>

namespace dss {

class SimulationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dss
