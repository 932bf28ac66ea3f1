// ShearState: everything the shear stage carries from one step to the next beyond the engine's
// own state: the references taken at its start, the cyclic controller's and cycle counters'
// state and the running records (liquefaction, extremes). Plain values only, no pointers or
// containers, so that a checkpoint can write it and read it back as it is.
#pragma once

#include <cstdint>

#include "dss/apparatus.hpp"

namespace dss {

struct ShearState {
  // References at the start of shear.
  double sigma_zz_0_Pa = 0.0;  // caps' mean sigma'_zz: the reference of delta_u and of CSR
  double height_0_m = 0.0;
  // Clock and counters.
  std::int64_t steps = 0;          // shear steps taken
  double elapsed_s = 0.0;          // time since the start of shear
  double next_sample_gamma = 0.0;  // monotonic: the strain of the next history row
  std::int64_t next_snapshot = 0;  // monotonic: index of the next snapshot strain
  // Cyclic: the command of the last step and the running records.
  double cycles = 0.0;            // f t, cycles applied (fractional)
  double tau_target_Pa = 0.0;     // stress control: the controller's target at the last step
  double gamma_rate_per_s = 0.0;  // the shear rate commanded at the last step
  double gamma_sa_max = 0.0;      // largest |gamma| sampled, fraction
  double r_u_max = 0.0;           // largest r_u sampled
  bool gamma_criterion_met = false;
  double cycles_at_gamma_criterion = 0.0;  // meaningful when gamma_criterion_met
  bool r_u_criterion_met = false;
  double cycles_at_r_u_criterion = 0.0;  // meaningful when r_u_criterion_met
  bool liquefied = false;
  double cycles_at_liquefaction = 0.0;  // meaningful when liquefied
  double tau_error_max_Pa = 0.0;        // stress control: largest |tau - target| at a sample
  double height_change_max_m = 0.0;     // largest |h - h_0| at a sample
  // Drained: the caps' servo state (the integral term of each cap's speed).
  CapServo servo_top, servo_bottom;
  bool stopped_at_gamma_limit = false;  // cyclic: |gamma| reached gamma_max and the run stopped
};

}  // namespace dss
