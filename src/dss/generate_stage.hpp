// The generate stage (docs/PHYSICS.md): balls placed at random at a reduced radius (or given by
// a balls file), grown linearly to their final radius, then settled (calmed) until they barely
// move. Phases of RunPosition: 0 not started, 1 growing, 2 settling, 3 nothing to do (a given
// specimen already at its final radii, at rest: it goes to consolidation as it is). A pluviation
// case is handed to PluviateStage (phases 4 and 5).
#pragma once

#include <cstdint>

namespace dss {

class DssRun;

class GenerateStage {
 public:
  explicit GenerateStage(DssRun& run) : run_(run) {}
  // From the position reached to the stage's end; then the position moves to consolidate.
  void run();

 private:
  void place();   // phase 0: the engine with the placed balls
  void grow();    // phase 1
  void settle();  // phase 2
  void finish();
  // Checks the specimen and records a row when `steps` steps of a phase are a row's multiple.
  void sample_if_due(std::int64_t steps);
  std::int64_t total_steps() const;  // growth and the most settling: what progress counts to

  DssRun& run_;
};

}  // namespace dss
