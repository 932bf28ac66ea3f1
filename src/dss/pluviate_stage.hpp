// The generate stage by pluviation (docs/PHYSICS.md, "Pluviation"): the balls rain in under
// gravity in batches (phase 4 of RunPosition), fall, land and are calmed until they barely move
// (phase 5),
// then the balls above the specimen height are removed and the top cap is placed on the highest
// ball left. GenerateStage hands a pluviation case over to it.
#pragma once

#include <cstdint>
#include <vector>

#include "dss/pluviation.hpp"

namespace dss {

class DssRun;

// The phases of RunPosition this stage uses (GenerateStage's are 0 to 3).
inline constexpr int kRainingPhase = 4, kRainSettlingPhase = 5;

class PluviateStage {
 public:
  explicit PluviateStage(DssRun& run);
  // From the position reached to the stage's end; then the position moves to consolidate.
  void run();

 private:
  void start();   // phase 0: the engine with the first batch
  void rain();    // phase 4: a batch every plan_.steps_per_batch steps
  void settle();  // phase 5
  void finish();  // levelling, the top cap, gravity for the stages that follow
  void sample_if_due(std::int64_t steps);
  std::int64_t batches() const { return static_cast<std::int64_t>(starts_.size()) - 1; }
  std::int64_t rain_steps() const { return batches() * plan_.steps_per_batch; }
  // Settling steps before the last batch has surely landed; calming starts there.
  std::int64_t landing_steps() const;

  DssRun& run_;
  RainPlan plan_;
  std::vector<double> diameters_m_;
  std::vector<std::int64_t> starts_;
};

}  // namespace dss
