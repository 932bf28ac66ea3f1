#include "study/misfit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace study {

namespace {

// A reading this far (in % of strain) past the run's last sample still takes that sample: the run
// stops within one sample interval of its final strain.
constexpr double kEndSlack_pct = 0.05;

// The run's value of `field` at strain gamma_pct, linear between samples; nullopt outside the
// run's strains or where a sample is NaN.
std::optional<double> at_strain(const std::vector<report::ShearSample>& shear, double gamma_pct,
                                double report::ShearSample::*field) {
  if (shear.empty()) return std::nullopt;
  if (gamma_pct < shear.front().gamma_pct) return std::nullopt;
  if (gamma_pct >= shear.back().gamma_pct) {
    if (gamma_pct - shear.back().gamma_pct > kEndSlack_pct) return std::nullopt;
    const double v = shear.back().*field;
    return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
  }
  const auto it =
      std::upper_bound(shear.begin(), shear.end(), gamma_pct,
                       [](double g, const report::ShearSample& s) { return g < s.gamma_pct; });
  const report::ShearSample& b = *it;
  const report::ShearSample& a = *(it - 1);
  const double va = a.*field, vb = b.*field;
  if (!std::isfinite(va) || !std::isfinite(vb)) return std::nullopt;
  const double span = b.gamma_pct - a.gamma_pct;
  const double t = span > 0.0 ? (gamma_pct - a.gamma_pct) / span : 0.0;
  return va + t * (vb - va);
}

}  // namespace

RunMisfit run_misfit(const results::LabTest& lab, const std::vector<report::ShearSample>& shear,
                     double e_c_run, const MisfitSpec& m) {
  RunMisfit r;
  double sum_r = 0.0, sum_v = 0.0;
  for (const results::LabPoint& p : lab.points) {
    if (p.gamma_pct < m.gamma_min_pct) continue;
    if (const auto ratio = at_strain(shear, p.gamma_pct, &report::ShearSample::stress_ratio)) {
      const double d = *ratio - lab.stress_ratio(p);
      sum_r += d * d;
      ++r.stress_ratio_points;
    }
    if (std::isfinite(p.eps_v_pct)) {
      if (const auto ev = at_strain(shear, p.gamma_pct, &report::ShearSample::eps_v_pct)) {
        const double d = *ev - p.eps_v_pct;
        sum_v += d * d;
        ++r.eps_v_points;
      }
    }
  }
  if (r.stress_ratio_points) r.stress_ratio_rms = std::sqrt(sum_r / r.stress_ratio_points);
  if (r.eps_v_points) r.eps_v_rms_pct = std::sqrt(sum_v / r.eps_v_points);
  r.e_c_run = e_c_run;
  // The first reading above zero strain, if it is small enough to stand for the initial slope.
  const results::LabPoint* first = nullptr;
  for (const results::LabPoint& p : lab.points) {
    if (p.gamma_pct > 0.0 && (!first || p.gamma_pct < first->gamma_pct)) first = &p;
  }
  double eg = 0.0;
  const double first_ratio = first ? lab.stress_ratio(*first) : 0.0;
  if (first && first->gamma_pct <= m.modulus_gamma_max_pct && std::isfinite(first_ratio) &&
      first_ratio != 0.0) {
    if (const auto ratio = at_strain(shear, first->gamma_pct, &report::ShearSample::stress_ratio)) {
      r.modulus_gamma_pct = first->gamma_pct;
      r.modulus_rel_error = *ratio / first_ratio - 1.0;
      eg = r.modulus_rel_error / m.modulus_scale;
    }
  }
  const double er = r.stress_ratio_rms / m.stress_ratio_scale;
  const double ev = r.eps_v_rms_pct / m.eps_v_scale_pct;
  const double ee = (e_c_run - lab.e_c) / m.e_c_scale;
  r.value = m.stress_ratio_weight * er * er + m.eps_v_weight * ev * ev + m.e_c_weight * ee * ee +
            m.modulus_weight * eg * eg;
  return r;
}

}  // namespace study
