// Sample: one row of a DSS run's record (history.csv), in SI units and fractions; the writer
// converts to the columns' units (kPa, %), as the history schema below says.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace dss {

enum class Stage { generate, consolidate, shear };
const char* stage_name(Stage s);

struct Sample {
  Stage stage = Stage::generate;
  std::int64_t step = 0;
  double time_s = 0.0;
  double gamma = 0.0;         // boundary shear strain tan(theta)
  double tau_xz_Pa = 0.0;     // from the caps
  double sigma_zz_Pa = 0.0;   // from the caps (mean of both)
  double stress_ratio = 0.0;  // tau_xz / sigma_zz (caps)
  double eps_v = 0.0;         // (h_ref - h) / h_ref, contraction positive
  double void_ratio = 0.0;    // measurement sphere
  double k_ms = 0.0;          // sigma_xx / sigma_zz in the sphere
  double k_wall = 0.0;        // lateral wall pressure / cap sigma_zz
  double coordination = 0.0;
  double unbalanced_ratio = 0.0;
  // Beyond the contract's first columns:
  double tau_xz_ms_Pa = 0.0;
  double sigma_xx_ms_Pa = 0.0;
  double sigma_yy_ms_Pa = 0.0;
  double sigma_zz_ms_Pa = 0.0;
  double sigma_top_Pa = 0.0;
  double sigma_bottom_Pa = 0.0;
  double lateral_pressure_Pa = 0.0;
  double height_m = 0.0;
  double void_ratio_global = 0.0;
  double kinetic_energy_J = 0.0;
  // Constant-volume and cyclic shearing (0 in other stages and where they do not apply):
  double delta_u_Pa = 0.0;     // equivalent excess pore pressure sigma'_zz0 - sigma'_zz (caps)
  double r_u = 0.0;            // delta_u / sigma'_zz0
  double cycles = 0.0;         // cyclic: cycles applied, f t
  double tau_target_Pa = 0.0;  // stress-controlled cyclic: the controller's target
  // Directions in the x-z plane, from +z, positive toward -x (where shearing in +x turns them),
  // radians in (-pi/2, pi/2] (dss/fabric.hpp; 0 where undefined: no stress, no strong contact):
  double sigma1_angle_rad = 0.0;  // major principal stress of the measurement sphere
  double fabric_angle_rad = 0.0;  // major direction of its strong contacts' fabric tensor
};

// history.csv's schema: the columns "stage" (stage_name) and "step", then one real-valued column
// per entry of history_columns(), in that order. Each column's name carries its unit; its value
// is `scale` times the Sample member, written with `digits` significant digits. The writer
// (history_header, history_row), the report's reader and the tests all take the columns from
// here (README.md lists the outputs).
inline constexpr const char* kStageColumn = "stage";
inline constexpr const char* kStepColumn = "step";

struct HistoryColumn {
  const char* name;
  double Sample::*member;
  double scale;  // column value = scale x member (SI or fraction -> the unit of the name)
  int digits;
};

std::span<const HistoryColumn> history_columns();
// The column of a Sample member (throws std::out_of_range for a member with no column).
const HistoryColumn& history_column(double Sample::*member);

// The CSV header and one row.
std::string history_header();
std::string history_row(const Sample& s);

}  // namespace dss
