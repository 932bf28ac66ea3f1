// The consolidate stage (docs/PHYSICS.md): both caps close at the platen speed until their mean
// stress reaches the target, then each cap's servo holds its own stress at the target until the
// specimen is in equilibrium. Phases of RunPosition: 0 not started, 1 closing, 2 the servo.
#pragma once

#include <cstdint>

#include "dss/apparatus.hpp"

namespace dss {

class DssRun;

class ConsolidateStage {
 public:
  // Sets the stage's materials, wall friction and time step (on a resumed stage too).
  explicit ConsolidateStage(DssRun& run);
  // From the position reached to the stage's end; then the position moves to shear.
  void run();

 private:
  void close_platens();         // phase 1, started when phase is 0
  void servo_to_equilibrium();  // phase 2
  // One servo step: each cap's speed toward its target from the readings b.
  void servo_caps(const BoundaryReadings& b);
  // Every kEquilibriumCheckEvery servo steps: notes the unbalanced force ratio and says whether
  // both caps are within tolerance of the target and the ratio below its tolerance.
  bool at_equilibrium();
  // Checks the specimen and records a row when `steps` is a row's multiple.
  void sample_if_due(std::int64_t steps);
  void finish();

  DssRun& run_;
};

}  // namespace dss
