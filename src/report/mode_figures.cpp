// The figures of the constant-volume and cyclic shear modes (docs/MODES.md).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "report/figure_parts.hpp"
#include "report/gnuplot.hpp"

namespace report::figure_parts {

// The figures of the constant-volume and cyclic modes, for the runs that have them: the stress
// path (tau against sigma'_zz), r_u against strain (constant volume, monotonic), the hysteresis
// loops (tau against gamma) and r_u and gamma against the number of cycles (cyclic).
void add_mode_figures(const std::vector<RunData>& runs, const std::filesystem::path& gp_dir,
                      const FigureOptions& options, std::vector<PlotJob>& jobs, FigureSet& set) {
  std::vector<std::size_t> undrained_monotonic, cyclic, with_path;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].shear.empty()) continue;
    if (runs[k].shear_mode == dss::ShearMode::cyclic) cyclic.push_back(k);
    if (runs[k].shear_mode == dss::ShearMode::constant_volume) undrained_monotonic.push_back(k);
    if (runs[k].shear_mode != dss::ShearMode::drained) with_path.push_back(k);
  }
  if (with_path.empty()) return;
  for (std::size_t k : with_path) {
    const std::vector<ShearSample>& s = runs[k].shear;
    DataFile f((gp_dir / fmt::format("mode{}.dat", k)).string());
    f.line("# {}: shear stage of {}/history.csv", runs[k].label, runs[k].dir);
    f.line("# gamma_pct tau_xz_kPa sigma_zz_kPa r_u cycles");
    // Cyclic loops need every sample to close; monotonic curves are thinned as the others.
    const std::size_t stride =
        runs[k].shear_mode == dss::ShearMode::cyclic
            ? 1
            : std::max<std::size_t>(
                  1, (s.size() + options.max_curve_points - 1) / options.max_curve_points);
    for (std::size_t i = 0; i < s.size(); i += stride) {
      f.line("{} {} {} {} {}", fmt_value(s[i].gamma_pct), fmt_value(s[i].tau_xz_kPa),
             fmt_value(s[i].sigma_zz_kPa), fmt_value(s[i].r_u), fmt_value(s[i].cycles));
    }
    f.close();
  }
  const auto plot_runs = [&](const std::vector<std::size_t>& which, const std::string& using_cols) {
    std::vector<std::string> plots;
    for (std::size_t k : which) {
      plots.push_back(
          fmt::format("'mode{}.dat' using {} with lines lw 1.5 lc rgb '{}' title {} noenhanced", k,
                      using_cols, run_colour(k), gnuplot_quote(runs[k].label)));
    }
    return "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
  };
  const std::string frame =
      "reset\nset encoding utf8\nset datafile missing 'NaN'\nset grid lc rgb '#dddddd'\n"
      "set key outside below center horizontal box lc rgb '#bbbbbb' samplen 3 spacing 1.1\n"
      "set mxtics 2\nset mytics 2\n";
  jobs.push_back({"stress_path", 800, 600,
                  frame +
                      "set xlabel \"Vertical effective stress, σ'_{zz} (kPa)\"\n"
                      "set ylabel \"Shear stress, τ_{xz} (kPa)\"\nset xrange [0:*]\n" +
                      plot_runs(with_path, "3:2")});
  set.curves.push_back(
      {"stress_path.png", "stress_path.svg",
       "Stress path: shear stress τ_xz against the caps' vertical effective stress σ'_zz "
       "(constant-volume and cyclic runs; at constant volume the drop of σ'_zz is the "
       "equivalent excess pore pressure Δu)."});
  if (!undrained_monotonic.empty()) {
    jobs.push_back({"pore_pressure", 800, 600,
                    strain_axes("Excess pore pressure ratio, r_u = Δu/σ'_{zz0}") +
                        plot_runs(undrained_monotonic, "1:4")});
    set.curves.push_back(
        {"pore_pressure.png", "pore_pressure.svg",
         "Constant volume: equivalent excess pore pressure ratio r_u = (σ'_zz0 − σ'_zz)/σ'_zz0 "
         "against shear strain (negative: dilation raises σ'_zz)."});
  }
  if (!cyclic.empty()) {
    jobs.push_back({"hysteresis", 800, 600,
                    frame +
                        "set xlabel \"Shear strain, γ_{xz} (%)\"\nset ylabel \"Shear stress, "
                        "τ_{xz} (kPa)\"\n" +
                        plot_runs(cyclic, "1:2")});
    set.curves.push_back(
        {"hysteresis.png", "hysteresis.svg",
         "Cyclic: hysteresis loops, shear stress τ_xz against shear strain γ_xz."});
    jobs.push_back(
        {"r_u_cycles", 800, 600,
         frame +
             "set xlabel 'Number of cycles, N'\nset ylabel \"Excess pore pressure ratio, r_u\"\n"
             "set xrange [0:*]\n" +
             plot_runs(cyclic, "5:4")});
    set.curves.push_back(
        {"r_u_cycles.png", "r_u_cycles.svg",
         "Cyclic: equivalent excess pore pressure ratio r_u against the number of cycles "
         "(0 throughout in a drained test)."});
    jobs.push_back(
        {"strain_cycles", 800, 600,
         frame +
             "set xlabel 'Number of cycles, N'\nset ylabel \"Shear strain, γ_{xz} (%)\"\n"
             "set xrange [0:*]\n" +
             plot_runs(cyclic, "5:1")});
    set.curves.push_back(
        {"strain_cycles.png", "strain_cycles.svg",
         "Cyclic: shear strain γ_xz against the number of cycles (the liquefaction criterion "
         "is a single amplitude |γ| of 3.75 % by default)."});
  }
}

}  // namespace report::figure_parts
