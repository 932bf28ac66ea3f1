// RunState: everything a DssRun changes as it goes, apart from the engine's own state
// (dem::Simulation), as plain values. A checkpoint saves it field by field and a resumed run
// continues from it to the same bits.
//
// Adding state: a member of DssRun that changes during a run (a new stage's counter, a servo's
// memory, a cyclic test's direction) must live in RunPosition or RunState, not in a local of a
// stage loop; it is then saved by DssRun::state() and restored by DssRun's resuming constructor,
// and encoded in results/checkpoint_codec.cpp (encode/decode of RunState, whose static_assert on
// the struct sizes fails until the new field is added there; bump kCheckpointFormat too).
#pragma once

#include <cstdint>
#include <vector>

#include "dss/sample.hpp"
#include "dss/shear_state.hpp"

namespace dss {

// The end of consolidation, as the paper's Table 2 reports it.
struct ConsolidationResult {
  double e_c = 0.0;            // measurement sphere
  double e_c_global = 0.0;     // whole specimen volume
  double sigma_zz_c_Pa = 0.0;  // measurement sphere
  double sigma_zz_caps_Pa = 0.0;
  double k0 = 0.0;       // sphere sigma_xx / sigma_zz
  double k0_wall = 0.0;  // lateral wall pressure / cap sigma_zz
  double height_m = 0.0;
  double unbalanced_ratio = 0.0;
  bool equilibrium_reached = false;
  // The measurement sphere's major principal stress and strong-contact fabric directions
  // (Sample::sigma1_angle_rad, fabric_angle_rad).
  double sigma1_angle_rad = 0.0;
  double fabric_angle_rad = 0.0;
};

// Where a run is, to the step: the stage, the phase within it, and the loop variables of that
// phase. A stage loop keeps nothing between its steps outside this struct, so a checkpoint taken
// between two steps resumes the loop where it stopped.
struct RunPosition {
  Stage stage = Stage::generate;
  int phase = 0;                 // 0: the stage has not started; then stage-specific
  std::int64_t phase_steps = 0;  // steps done in the current phase
  bool finished = false;         // every stage done
  // generate: placement radius, the radius reached while growing, the mean speed while settling
  double placement_radius_m = 0.0;
  double radius_now_m = 0.0;
  double mean_speed_m_s = 0.0;
  // consolidate: the servo phase's last unbalanced force ratio and whether it reached equilibrium
  double unbalanced_ratio = 1.0;
  bool equilibrium = false;
  // shear: consecutive samples with the servo far from its target (the rest of the shear stage's
  // state is ShearState)
  std::int64_t servo_lost_samples = 0;
};

struct RunState {
  RunPosition position;
  ConsolidationResult consolidation;
  std::vector<Sample> samples;
  double cap_area_m2 = 0.0;
  double radius_m = 0.0;
  double initial_height_m = 0.0;
  double height_ref_m = 0.0;
  double solid_volume_m3 = 0.0;
  double wall_dashpot = 0.0;
  double servo_max_error_Pa = 0.0;
  std::int64_t servo_outside = 0;
  ShearState shear;
};

}  // namespace dss
