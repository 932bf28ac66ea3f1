// The cycle-by-cycle record of a cyclic test, from its shear-stage samples: per loading cycle the
// strain and stress extremes, the largest r_u, the secant shear modulus and the damping ratio of
// its hysteresis loop (the usual reduction of cyclic DSS data).
#pragma once

#include <cstdint>
#include <vector>

#include "dss/sample.hpp"

namespace dss {

struct CycleRecord {
  std::int64_t cycle = 0;                     // 1 for the first cycle
  double gamma_max = 0.0, gamma_min = 0.0;    // fraction
  double tau_max_Pa = 0.0, tau_min_Pa = 0.0;  // caps
  double r_u_max = 0.0;
  double eps_v_end = 0.0;  // at the cycle's last sample, fraction
  double gamma_end = 0.0;  // at the cycle's last sample
  double tau_end_Pa = 0.0;
  // Secant modulus through the loop's strain extremes, (tau(gamma_max) - tau(gamma_min)) /
  // (gamma_max - gamma_min); 0 when the strain did not move.
  double secant_modulus_Pa = 0.0;
  // Loop damping ratio W_d / (4 pi W_s): W_d the loop's area (closed trapezoid integral of
  // tau d gamma), W_s = 1/2 G_sec gamma_a^2 with gamma_a half the double amplitude.
  double damping_ratio = 0.0;
  bool complete = false;  // the samples span the whole cycle
};

// Splits the shear stage's samples by cycle (a sample at cycles = N.0 closes cycle N and opens
// N + 1) and reduces each; `samples_per_cycle` tells a complete cycle from a cut one.
std::vector<CycleRecord> cycle_table(const std::vector<Sample>& samples,
                                     std::int64_t samples_per_cycle);

}  // namespace dss
