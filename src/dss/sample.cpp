#include "dss/sample.hpp"

#include <fmt/format.h>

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

std::string history_header() {
  return "stage,step,time_s,gamma_pct,tau_xz_kPa,sigma_zz_kPa,stress_ratio,eps_v_pct,void_ratio,"
         "k_ms,k_wall,coordination,unbalanced_ratio,tau_xz_ms_kPa,sigma_xx_ms_kPa,"
         "sigma_yy_ms_kPa,sigma_zz_ms_kPa,sigma_top_kPa,sigma_bottom_kPa,lateral_pressure_kPa,"
         "height_mm,void_ratio_global,kinetic_energy_J,delta_u_kPa,r_u,cycles,tau_target_kPa\n";
}

std::string history_row(const Sample& s) {
  return fmt::format(
      "{},{},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.5g},{:.5g},{:.6g},"
      "{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.8g},{:.6g},{:.5g},{:.6g},{:.6g},{:.6g},{:.6g}"
      "\n",
      stage_name(s.stage), s.step, s.time_s, 100.0 * s.gamma, 1e-3 * s.tau_xz_Pa,
      1e-3 * s.sigma_zz_Pa, s.stress_ratio, 100.0 * s.eps_v, s.void_ratio, s.k_ms, s.k_wall,
      s.coordination, s.unbalanced_ratio, 1e-3 * s.tau_xz_ms_Pa, 1e-3 * s.sigma_xx_ms_Pa,
      1e-3 * s.sigma_yy_ms_Pa, 1e-3 * s.sigma_zz_ms_Pa, 1e-3 * s.sigma_top_Pa,
      1e-3 * s.sigma_bottom_Pa, 1e-3 * s.lateral_pressure_Pa, 1e3 * s.height_m, s.void_ratio_global,
      s.kinetic_energy_J, 1e-3 * s.delta_u_Pa, s.r_u, s.cycles, 1e-3 * s.tau_target_Pa);
}

}  // namespace dss
