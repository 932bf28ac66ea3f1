// The four curve figures against shear strain (the paper's Figs. 5-8): runs and lab tests overlaid;
// and the rotation of the major principal stress and of the strong-contact fabric against strain.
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

namespace {

struct CurveFigure {
  std::string base, ylabel, caption;
  std::string extra;           // e.g. a y range
  int run_column, lab_column;  // data column of the y value; lab_column 0: no lab data
  int run_second_column = 0;   // a second dashed curve per run (k from the sphere)
  std::string first_suffix, second_suffix;
};

}  // namespace

void add_curve_figures(const std::vector<RunData>& runs, const std::vector<results::LabTest>& labs,
                       const std::filesystem::path& gp_dir, const FigureOptions& options,
                       std::vector<PlotJob>& jobs, FigureSet& set) {
  auto data_path = [&](const std::string& name) { return (gp_dir / name).string(); };
  // --- curve data: run k -> run<k>.dat (gamma tau ratio eps_v k_wall k_ms), lab k -> lab<k>.dat
  std::vector<bool> run_has_curves(runs.size(), false);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::vector<ShearSample>& s = runs[k].shear;
    // A cyclic run goes back and forth in strain: it has its own figures (below), not these.
    if (s.empty() || runs[k].shear_mode == dss::ShearMode::cyclic) continue;
    run_has_curves[k] = true;
    DataFile f(data_path(fmt::format("run{}.dat", k)));
    f.line("# {}: shear stage of {}/history.csv", runs[k].label, runs[k].dir);
    f.line("# gamma_pct tau_xz_kPa stress_ratio eps_v_pct k_wall k_ms");
    const std::size_t stride = std::max<std::size_t>(
        1, (s.size() + options.max_curve_points - 1) / options.max_curve_points);
    for (std::size_t i = 0; i < s.size(); i += stride) {
      const ShearSample& r = s[i];
      f.line("{} {} {} {} {} {}", fmt_value(r.gamma_pct), fmt_value(r.tau_xz_kPa),
             fmt_value(r.stress_ratio), fmt_value(r.eps_v_pct), fmt_value(r.k_wall),
             fmt_value(r.k_ms));
    }
    if ((s.size() - 1) % stride != 0) {  // keep the last point, so the curve ends where the run did
      const ShearSample& r = s.back();
      f.line("{} {} {} {} {} {}", fmt_value(r.gamma_pct), fmt_value(r.tau_xz_kPa),
             fmt_value(r.stress_ratio), fmt_value(r.eps_v_pct), fmt_value(r.k_wall),
             fmt_value(r.k_ms));
    }
    f.close();
  }
  std::vector<bool> lab_has_curves(labs.size(), false);
  for (std::size_t k = 0; k < labs.size(); ++k) {
    if (labs[k].points.empty()) continue;
    lab_has_curves[k] = true;
    DataFile f(data_path(fmt::format("lab{}.dat", k)));
    f.line("# {}: {}", labs[k].test_id, labs[k].file);
    f.line("# gamma_pct tau_xz_kPa stress_ratio eps_v_pct");
    for (const results::LabPoint& p : labs[k].points) {
      f.line("{} {} {} {}", fmt_value(p.gamma_pct), fmt_value(p.tau_xz_kPa),
             fmt_value(labs[k].stress_ratio(p)), fmt_value(p.eps_v_pct));
    }
    f.close();
  }

  const std::vector<CurveFigure> curves = {
      {"shear_stress", "Shear stress, τ_{xz} (kPa)",
       "Shear stress τ_xz against shear strain γ_xz (paper Figs. 2a, 3a, 5a, 6a).",
       "set yrange [0:*]\n", 2, 2, 0, "", ""},
      {"stress_ratio", "Stress ratio, τ_{xz}/σ'_{zz}",
       "Stress ratio τ_xz/σ'_zz against shear strain (paper Figs. 3b, 5b, 6b, 7a).",
       "set yrange [0:*]\n", 3, 3, 0, "", ""},
      {"volumetric_strain", "Volumetric strain, ε_v (%)  (contraction +)",
       "Volumetric strain ε_v against shear strain, contraction positive (paper Figs. 2b, 3c, 5c, "
       "6c, 7b).",
       "", 4, 4, 0, "", ""},
      {"lateral_stress", "Coefficient of lateral stress, k = σ'_{xx}/σ'_{zz}",
       "Coefficient of lateral stress k against shear strain (paper Fig. 8): solid from the "
       "lateral "
       "wall's mean radial pressure (k_wall), dashed from the measurement sphere (k_ms). The lab "
       "device does not measure it.",
       "", 5, 0, 6, " (wall)", " (sphere)"},
  };
  for (const CurveFigure& c : curves) {
    std::string body = strain_axes(c.ylabel) + c.extra;
    std::vector<std::string> plots;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!run_has_curves[k]) continue;
      plots.push_back(
          fmt::format("'run{}.dat' using 1:{} with lines lw 2 lc rgb '{}' title {} noenhanced", k,
                      c.run_column, run_colour(k), gnuplot_quote(runs[k].label + c.first_suffix)));
      if (c.run_second_column) {
        plots.push_back(fmt::format(
            "'run{}.dat' using 1:{} with lines lw 2 dt 2 lc rgb '{}' title {} noenhanced", k,
            c.run_second_column, run_colour(k), gnuplot_quote(runs[k].label + c.second_suffix)));
      }
    }
    if (c.lab_column) {
      for (std::size_t k = 0; k < labs.size(); ++k) {
        if (!lab_has_curves[k]) continue;
        plots.push_back(
            fmt::format("'lab{}.dat' using 1:{} with linespoints lw 1.5 dt 3 pt {} ps 0.8 lc rgb "
                        "'#333333' title {} noenhanced",
                        k, c.lab_column, 4 + 2 * static_cast<int>(k % 4),
                        gnuplot_quote(labs[k].test_id + " (lab)")));
      }
    }
    if (plots.empty()) {
      body +=
          "set label 1 'no monotonic shear-stage data (cyclic runs: see the cyclic figures)' at "
          "graph 0.5, 0.5 center\nset xrange [0:10]\nset yrange [0:1]\n"
          "plot NaN notitle\n";
    } else {
      body += "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
    }
    jobs.push_back({c.base, 800, 600, body});
    set.curves.push_back({c.base + ".png", c.base + ".svg", c.caption});
  }
}

void add_rotation_figure(const std::vector<RunData>& runs, const std::filesystem::path& gp_dir,
                         const FigureOptions& options, std::vector<PlotJob>& jobs, FigureSet& set) {
  // --- run k -> rotation<k>.dat (gamma sigma1_angle fabric_angle), for the runs whose history has
  // the direction columns (older ones do not)
  std::vector<std::string> plots;
  bool any_cyclic = false;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::vector<ShearSample>& s = runs[k].shear;
    if (s.empty() || !runs[k].has_principal_angles) continue;
    const bool cyclic = runs[k].shear_mode == dss::ShearMode::cyclic;
    any_cyclic = any_cyclic || cyclic;
    DataFile f((gp_dir / fmt::format("rotation{}.dat", k)).string());
    f.line("# {}: shear stage of {}/history.csv", runs[k].label, runs[k].dir);
    f.line("# gamma_pct sigma1_angle_deg fabric_angle_deg");
    // Cyclic loops need every sample to close; monotonic curves are thinned as the others, the
    // last point kept.
    const std::size_t stride =
        cyclic ? 1
               : std::max<std::size_t>(
                     1, (s.size() + options.max_curve_points - 1) / options.max_curve_points);
    const auto row = [&](const ShearSample& r) {
      f.line("{} {} {}", fmt_value(r.gamma_pct), fmt_value(r.sigma1_angle_deg),
             fmt_value(r.fabric_angle_deg));
    };
    for (std::size_t i = 0; i < s.size(); i += stride) row(s[i]);
    if ((s.size() - 1) % stride != 0) row(s.back());
    f.close();
    plots.push_back(
        fmt::format("'rotation{}.dat' using 1:2 with lines lw 2 lc rgb '{}' title {} noenhanced", k,
                    run_colour(k), gnuplot_quote(runs[k].label + " (stress)")));
    plots.push_back(fmt::format(
        "'rotation{}.dat' using 1:3 with lines lw 2 dt 2 lc rgb '{}' title {} noenhanced", k,
        run_colour(k), gnuplot_quote(runs[k].label + " (fabric)")));
  }
  if (plots.empty()) return;  // no run has the columns: no figure
  std::string body = strain_axes("Angle from vertical, θ (°), + toward −x") +
                     "set yrange [-90:90]\nset ytics 30\nset mytics 3\n";
  if (any_cyclic) body += "set xrange [*:*]\n";  // cyclic strains go negative
  body += "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
  jobs.push_back({"principal-rotation", 800, 600, body});
  set.curves.push_back(
      {"principal-rotation.png", "principal-rotation.svg",
       "Rotation of the major principal stress (solid) and of the strong contacts' fabric "
       "(dashed) in the measurement sphere against shear strain: each direction's angle from the "
       "vertical in the x-z plane, positive toward −x, the sense in which shearing the top cap in "
       "+x turns it (docs/PHYSICS.md). Strong contacts: the ball-ball contacts inside the sphere "
       "whose normal force exceeds their mean."});
}

}  // namespace report::figure_parts
