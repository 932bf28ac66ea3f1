// Critical time step of the central-difference scheme for the linear law, from every mode of one
// contact (DESIGN.md): normal and tangential (rotation adds compliance), ball-ball and ball-wall,
// each with its damping ratio.
#pragma once

#include <vector>

#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

// Stability limit of a damped oscillator integrated by central differences:
// dt < (2/omega)(sqrt(1 + zeta^2) - zeta).
double damped_oscillator_limit(double omega_rad_s, double zeta);

struct CriticalTimeStep {
  double dt_s;            // the smallest limit over all modes
  const char* mode;       // which mode sets it, e.g. "ball-ball tangential"
};

// The bound over the lightest ball against the stiffest partner (ball or wall) of each material.
CriticalTimeStep critical_time_step(const Particles& particles, const MaterialTable& materials,
                                    const std::vector<Wall>& walls);

// PFC's multi-contact estimate min_i sqrt(m_i / k_i) with k_i the sum of the ball-property
// stiffnesses of ball i's current contacts (an estimate, reported in logs).
double pfc_time_step_estimate(const Particles& particles, const MaterialTable& materials,
                              int mean_contacts_per_ball);

}  // namespace dem
