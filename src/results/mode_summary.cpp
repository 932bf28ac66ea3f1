#include "results/mode_summary.hpp"

#include <algorithm>
#include <variant>

#include "dss/apparatus.hpp"
#include "dss/cycle_table.hpp"
#include "dss/summary.hpp"

namespace results {

void add_mode_keys(const dss::DssRun& run, nlohmann::json& j) {
  const dss::ShearSpec& sh = run.spec().shear;
  const dss::ShearState& st = run.shear_state();
  const bool cyclic = sh.mode == dss::ShearMode::cyclic;
  const bool undrained =
      sh.mode == dss::ShearMode::constant_volume || (cyclic && sh.cyclic.constant_volume);
  j["shear_mode"] = dss::shear_mode_name(sh.mode);
  j["lateral_boundary"] =
      run.spec().specimen.lateral == dss::LateralBoundary::rings ? "rings" : "cylinder";
  if (const auto* stack =
          std::get_if<dem::RingStackWall>(&run.simulation().walls()[dss::kLateral].shape)) {
    j["lateral_ring_count"] = stack->count;
    j["lateral_ring_height_mm"] = stack->ring_height_m() * 1e3;
  }
  j["sigma_zz_0_kPa"] = st.sigma_zz_0_Pa * 1e-3;
  j["shear_height_change_max_mm"] = st.height_change_max_m * 1e3;
  const std::vector<dss::Sample>& samples = run.samples();
  if (undrained) {
    double r_u_max = 0.0, du_max = 0.0, sigma_min = st.sigma_zz_0_Pa;
    const dss::Sample* last = nullptr;
    for (const dss::Sample& s : samples) {
      if (s.stage != dss::Stage::shear) continue;
      r_u_max = std::max(r_u_max, s.r_u);
      du_max = std::max(du_max, s.delta_u_Pa);
      sigma_min = std::min(sigma_min, s.sigma_zz_Pa);
      last = &s;
    }
    j["r_u_max"] = r_u_max;
    j["delta_u_max_kPa"] = du_max * 1e-3;
    j["sigma_zz_min_kPa"] = sigma_min * 1e-3;
    j["r_u_final"] = last ? last->r_u : 0.0;
    if (!cyclic) {
      const auto r5 = dss::at_gamma(samples, 0.05, &dss::Sample::r_u);
      j["r_u_at_5pct"] = r5 ? nlohmann::json(*r5) : nlohmann::json(nullptr);
    }
  }
  if (!cyclic) return;
  const dss::CyclicSpec& c = sh.cyclic;
  const bool stress = c.control == dss::CyclicControl::stress;
  j["cyclic_control"] = stress ? "stress" : "strain";
  j["cyclic_drainage"] = c.constant_volume ? "constant_volume" : "drained";
  j["cyclic_waveform"] = c.waveform == dss::Waveform::sine ? "sine" : "triangle";
  j["cyclic_frequency_Hz"] = c.frequency_Hz;
  j["csr"] = stress ? nlohmann::json(c.csr) : nlohmann::json(nullptr);
  j["tau_cyc_kPa"] =
      stress ? nlohmann::json(c.csr * st.sigma_zz_0_Pa * 1e-3) : nlohmann::json(nullptr);
  j["gamma_amplitude_pct"] =
      stress ? nlohmann::json(nullptr) : nlohmann::json(100.0 * c.gamma_amplitude);
  j["cycles_run"] = st.cycles;
  const char* criteria[] = {"either", "both", "gamma", "r_u"};
  j["liquefaction_criterion"] = criteria[static_cast<int>(c.criterion)];
  j["liquefaction_gamma_sa_pct"] = 100.0 * c.liquefaction_gamma_sa;
  j["liquefaction_r_u"] = c.liquefaction_r_u;
  j["liquefied"] = st.liquefied;
  const auto cycles_or_null = [](bool met, double n) {
    return met ? nlohmann::json(n) : nlohmann::json(nullptr);
  };
  j["cycles_to_liquefaction"] = cycles_or_null(st.liquefied, st.cycles_at_liquefaction);
  j["cycles_to_gamma_criterion"] =
      cycles_or_null(st.gamma_criterion_met, st.cycles_at_gamma_criterion);
  j["cycles_to_r_u_criterion"] = cycles_or_null(st.r_u_criterion_met, st.cycles_at_r_u_criterion);
  j["gamma_sa_max_pct"] = 100.0 * st.gamma_sa_max;
  j["cyclic_tau_error_max_kPa"] =
      stress ? nlohmann::json(st.tau_error_max_Pa * 1e-3) : nlohmann::json(nullptr);
  j["cyclic_stopped_at_gamma_limit"] = st.stopped_at_gamma_limit;
  nlohmann::json table = nlohmann::json::array();
  for (const dss::CycleRecord& r : dss::cycle_table(samples, c.samples_per_cycle)) {
    table.push_back({{"cycle", r.cycle},
                     {"complete", r.complete},
                     {"gamma_max_pct", 100.0 * r.gamma_max},
                     {"gamma_min_pct", 100.0 * r.gamma_min},
                     {"tau_max_kPa", r.tau_max_Pa * 1e-3},
                     {"tau_min_kPa", r.tau_min_Pa * 1e-3},
                     {"r_u_max", r.r_u_max},
                     {"eps_v_end_pct", 100.0 * r.eps_v_end},
                     {"gamma_end_pct", 100.0 * r.gamma_end},
                     {"tau_end_kPa", r.tau_end_Pa * 1e-3},
                     {"secant_modulus_MPa", r.secant_modulus_Pa * 1e-6},
                     {"damping_ratio", r.damping_ratio}});
  }
  j["cycle_table"] = table;
}

}  // namespace results
