// CaseSpec: everything a DSS run needs, in SI units, as typed plain data. The TOML keys, units,
// defaults and bounds live in io/case_config.cpp; the physics code never parses text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/material.hpp"

namespace dss {

struct SpecimenSpec {
  double diameter_m = 0.070;
  double height_m = 0.020;
  double ball_diameter_m = 0.002;
  std::int64_t n_balls = 10000;
  double specific_gravity = 2.67;  // density = 1000 kg/m3 x specific gravity
  std::uint64_t seed = 1;
  double density_kg_m3() const { return 1000.0 * specific_gravity; }
};

// Radius expansion (paper Fig. 4): placed at radius r / radius_multiplier, grown to r over
// growth_steps, then cycled until the mean ball speed falls below settle_speed_m_s.
struct GenerationSpec {
  double radius_multiplier = 0.0;  // 0: chosen so that the placement solid fraction is 0.25
  double friction = 0.0;           // ball-ball friction while growing and settling
  // Ball stiffness (normal and shear) while growing and settling; 0: the contact's. A fixed value
  // makes the specimen the same whatever [contact] stiffness follows (calibration compares runs
  // on one specimen).
  double stiffness_N_per_m = 0.0;
  std::int64_t growth_steps = 40000;
  double settle_speed_m_s = 1.0e-4;
  std::int64_t settle_max_steps = 100000;
  double dt_s = 0.5e-6;
  std::int64_t sample_every_steps = 2000;
};

struct ContactSpec {
  double normal_stiffness_N_per_m = 5.0e5;  // ball property K (series rule per contact)
  double shear_stiffness_N_per_m = 5.0e5;
  double friction = 0.2;
  dem::Damping damping{0.7, 0.0, 0.0};
};

struct WallSpec {
  double normal_stiffness_N_per_m = 5.0e5;
  double shear_stiffness_N_per_m = 5.0e5;
};

struct ConsolidationSpec {
  double sigma_zz_Pa = 100.0e3;
  double platen_speed_m_s = 2.0e-3;   // each cap
  double dt_s = 1.0e-6;
  double wall_friction = 0.0;
  double servo_alpha = 0.5;           // PFC servo relaxation factor
  double servo_max_speed_m_s = 2.0e-3;
  double sigma_tolerance_Pa = 0.5e3;
  double unbalanced_ratio_tolerance = 1.0e-3;
  std::int64_t equilibrium_max_steps = 200000;
  std::int64_t sample_every_steps = 2000;
};

enum class ShearMode { drained };

struct ShearSpec {
  ShearMode mode = ShearMode::drained;
  double rate_per_s = 2.5;            // rotation rate of the lateral wall, rad/s
  double dt_s = 0.5e-6;
  double gamma_max = 0.10;            // final boundary shear strain (fraction, not %)
  double cap_friction = 10.0;
  double lateral_friction = 0.0;
  double sigma_tolerance_Pa = 0.5e3;
  // A loose specimen contracts while sheared faster than the platen speed can follow: at full
  // size the caps, capped at 2 mm/s, lost 100 kPa by 8 % of strain. The caps' shear speed
  // gamma_dot h / 2 is ~24 mm/s; the servo may move at up to twice that.
  double servo_max_speed_m_s = 0.050;
  double sample_every_gamma = 2.5e-4; // history row every 0.025 % of strain
};

struct MeasurementSpec {
  double sphere_radius_m = 0.008;
};

struct OutputSpec {
  std::vector<double> snapshot_gamma;  // strains (fractions) for force chains and VTK
  bool vtk = true;
};

struct CaseSpec {
  std::string id;
  SpecimenSpec specimen;
  GenerationSpec generation;
  ContactSpec contact;
  WallSpec walls;
  ConsolidationSpec consolidation;
  ShearSpec shear;
  MeasurementSpec measurement;
  OutputSpec output{{0.0, 0.04}, true};
  double scale = 1.0;  // --scale applied (diameter and height multiplied by it)
};

// Applies --scale S: diameter, height and measurement sphere radius times S, balls times S^3.
void apply_scale(CaseSpec& spec, double scale);

}  // namespace dss
