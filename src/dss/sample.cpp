#include "dss/sample.hpp"

#include <fmt/format.h>

#include <iterator>
#include <numbers>
#include <stdexcept>

namespace dss {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::generate:
      return "generate";
    case Stage::consolidate:
      return "consolidate";
    case Stage::shear:
      return "shear";
  }
  return "?";
}

namespace {
constexpr double kPct = 100.0, kKPa = 1e-3, kMm = 1e3, kDeg = 180.0 / std::numbers::pi;
constexpr HistoryColumn kColumns[] = {
    {"time_s", &Sample::time_s, 1.0, 9},
    {"gamma_pct", &Sample::gamma, kPct, 6},
    {"tau_xz_kPa", &Sample::tau_xz_Pa, kKPa, 6},
    {"sigma_zz_kPa", &Sample::sigma_zz_Pa, kKPa, 6},
    {"stress_ratio", &Sample::stress_ratio, 1.0, 6},
    {"eps_v_pct", &Sample::eps_v, kPct, 6},
    {"void_ratio", &Sample::void_ratio, 1.0, 6},
    {"k_ms", &Sample::k_ms, 1.0, 6},
    {"k_wall", &Sample::k_wall, 1.0, 6},
    {"coordination", &Sample::coordination, 1.0, 5},
    {"unbalanced_ratio", &Sample::unbalanced_ratio, 1.0, 5},
    {"tau_xz_ms_kPa", &Sample::tau_xz_ms_Pa, kKPa, 6},
    {"sigma_xx_ms_kPa", &Sample::sigma_xx_ms_Pa, kKPa, 6},
    {"sigma_yy_ms_kPa", &Sample::sigma_yy_ms_Pa, kKPa, 6},
    {"sigma_zz_ms_kPa", &Sample::sigma_zz_ms_Pa, kKPa, 6},
    {"sigma_top_kPa", &Sample::sigma_top_Pa, kKPa, 6},
    {"sigma_bottom_kPa", &Sample::sigma_bottom_Pa, kKPa, 6},
    {"lateral_pressure_kPa", &Sample::lateral_pressure_Pa, kKPa, 6},
    {"height_mm", &Sample::height_m, kMm, 8},
    {"void_ratio_global", &Sample::void_ratio_global, 1.0, 6},
    {"kinetic_energy_J", &Sample::kinetic_energy_J, 1.0, 5},
    {"delta_u_kPa", &Sample::delta_u_Pa, kKPa, 6},
    {"r_u", &Sample::r_u, 1.0, 6},
    {"cycles", &Sample::cycles, 1.0, 6},
    {"tau_target_kPa", &Sample::tau_target_Pa, kKPa, 6},
    // Appended after every older column, so that those keep their places.
    {"sigma1_angle_deg", &Sample::sigma1_angle_rad, kDeg, 6},
    {"fabric_angle_deg", &Sample::fabric_angle_rad, kDeg, 6},
};
}  // namespace

std::span<const HistoryColumn> history_columns() {
  return kColumns;
}

const HistoryColumn& history_column(double Sample::*member) {
  for (const HistoryColumn& c : kColumns) {
    if (c.member == member) return c;
  }
  throw std::out_of_range("history_column: a Sample member without a history.csv column");
}

std::string history_header() {
  std::string out = std::string(kStageColumn) + "," + kStepColumn;
  for (const HistoryColumn& c : kColumns) out += std::string(",") + c.name;
  return out + "\n";
}

std::string history_row(const Sample& s) {
  fmt::memory_buffer row;
  fmt::format_to(std::back_inserter(row), "{},{}", stage_name(s.stage), s.step);
  for (const HistoryColumn& c : kColumns) {
    fmt::format_to(std::back_inserter(row), ",{:.{}g}", c.scale * (s.*c.member), c.digits);
  }
  row.push_back('\n');
  return fmt::to_string(row);
}

}  // namespace dss
