// Cyclic shearing: the loading waveform, the controller that makes the caps' shear stress follow
// its target, and the liquefaction criteria. Pure functions of the case and of ShearState, so the
// stage loop in dss_run.cpp only calls them.
#pragma once

#include "dss/case_spec.hpp"
#include "dss/shear_state.hpp"

namespace dss {

// The unit waveform at phase `cycles` (f t): 0 at 0, +1 at a quarter, 0 at a half, -1 at three
// quarters. Sine or triangle.
double waveform(Waveform w, double cycles);

// Strain control: the boundary strain the case asks for at time t_s.
double strain_target(const CyclicSpec& c, double t_s);

// Stress control: the caps' shear stress the case asks for at time t_s, Pa.
double stress_target(const CyclicSpec& c, double sigma_zz_0_Pa, double t_s);

// The shear rate d gamma/dt that takes the caps' mean shear stress tau_Pa toward target_Pa: a
// servo on the caps' contacts as the vertical one (apparatus.hpp). Moving both caps apart in x
// by (h/2) gamma_dot dt changes the caps' mean shear stress at once by
// (k_s (h/2) gamma_dot dt + c_s (h/2) gamma_dot) / A, k_s and c_s summed over a cap's contacts;
// the rate asks for `alpha` of the error per step, capped at max_rate_per_s. No contact: 0.
double stress_control_rate(double tau_Pa, double target_Pa, double area_m2, double height_m,
                           double dt_s, double shear_stiffness_sum_N_per_m, int contacts,
                           double shear_dashpot_per_contact_N_s_per_m, double alpha,
                           double max_rate_per_s);

// Records a cyclic-stage sample (strain gamma, r_u, at cycles) in the state: the running
// extremes and each criterion the first time it is met; sets `liquefied` as the case's
// criterion says. r_u is 0 in a drained test, where only the strain criterion can be met.
void note_cyclic_sample(const CyclicSpec& c, double gamma, double r_u, double cycles,
                        ShearState& s);

}  // namespace dss
