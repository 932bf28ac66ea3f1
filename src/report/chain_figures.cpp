// Each run's force chains (a central x-z slab at each saved strain, the paper's Fig. 9) and the
// rose of its strong contacts' orientations.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/fabric.hpp"
#include "report/figure_parts.hpp"
#include "report/gnuplot.hpp"

namespace report::figure_parts {

namespace {

constexpr int kWidthClasses = 10;      // force-chain line widths: fn / fn_max in 10 classes
constexpr double kMaxLineWidth = 3.0;  // the strongest class, gnuplot line width units

// Summarises each snapshot of `run` into rf.snapshots and returns the contacts of each one's
// slab; `fn_max` becomes the largest normal force in any slab.
std::vector<std::vector<std::size_t>> summarise_snapshots(const RunData& run,
                                                          const FigureOptions& options,
                                                          RunFigures& rf, double& fn_max) {
  std::vector<std::vector<std::size_t>> slabs;
  fn_max = 0.0;
  for (const ForceChainSnapshot& snap : run.force_chains) {
    const double thickness_m = options.slab_thickness_mm ? *options.slab_thickness_mm * 1e-3
                                                         : mean_branch_length_m(snap.contacts);
    slabs.push_back(
        slab_contacts(snap.contacts, mean_contact_y_m(snap.contacts), 0.5 * thickness_m));
    ForceChainSummary sum;
    sum.gamma_pct = snap.gamma_pct;
    sum.contacts = snap.contacts.size();
    sum.slab_contacts = slabs.back().size();
    sum.slab_thickness_mm = thickness_m * 1e3;
    for (std::size_t i : slabs.back()) sum.max_fn_N = std::max(sum.max_fn_N, snap.contacts[i].fn_N);
    sum.rose = strong_contact_rose(snap.contacts, options.rose_bin_deg);
    fn_max = std::max(fn_max, sum.max_fn_N);
    rf.snapshots.push_back(sum);
  }
  return slabs;
}

// The force-chain figure of snapshot s of run k (file names from `name`), its line widths in
// classes of `fn_max`.
FigureFile add_chain_figure(const RunData& run, std::size_t k, std::size_t s,
                            const std::string& name, const std::vector<std::size_t>& slab,
                            const ForceChainSummary& sum, double fn_max,
                            const std::filesystem::path& gp_dir, std::vector<PlotJob>& jobs) {
  auto data_path = [&](const std::string& file) { return (gp_dir / file).string(); };
  const ForceChainSnapshot& snap = run.force_chains[s];
  const std::string data = fmt::format("chains_{}_{}.dat", k, s);
  DataFile f(data_path(data));
  f.line("# {} at gamma = {:.2f} %: contacts in the slab |y - y_mid| < {:.3f} mm", run.label,
         snap.gamma_pct, 0.5 * sum.slab_thickness_mm);
  f.line("# x1_mm z1_mm dx_mm dz_mm width_class fn_N");
  double x_lo = 1e300, x_hi = -1e300, z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i : slab) {
    const results::ForceChainContact& c = snap.contacts[i];
    const int cls = fn_max > 0.0
                        ? std::clamp(static_cast<int>(std::ceil(kWidthClasses * c.fn_N / fn_max)),
                                     1, kWidthClasses)
                        : 1;
    f.line("{:.6g} {:.6g} {:.6g} {:.6g} {} {:.6g}", c.first_m.x * 1e3, c.first_m.z * 1e3,
           (c.second_m.x - c.first_m.x) * 1e3, (c.second_m.z - c.first_m.z) * 1e3, cls, c.fn_N);
    for (const dem::Vec3& p : {c.first_m, c.second_m}) {
      x_lo = std::min(x_lo, p.x * 1e3);
      x_hi = std::max(x_hi, p.x * 1e3);
      z_lo = std::min(z_lo, p.z * 1e3);
      z_hi = std::max(z_hi, p.z * 1e3);
    }
  }
  f.close();
  const std::string base = fmt::format("forcechains_{}_gamma_{:.2f}pct", name, snap.gamma_pct);
  std::string body =
      "reset\nset encoding utf8\nunset key\nset size ratio -1\n"
      "set xlabel 'x (mm)'\nset ylabel 'z (mm)'\nset tics out\n";
  body +=
      fmt::format("set title {} noenhanced\n",
                  gnuplot_quote(fmt::format("{}   γ = {:.2f} %   {} contacts in a {:.2f} mm slab, "
                                            "max fn = {:.4g} N",
                                            run.label, snap.gamma_pct, sum.slab_contacts,
                                            sum.slab_thickness_mm, sum.max_fn_N)));
  for (int cls = 1; cls <= kWidthClasses; ++cls) {
    body += fmt::format("set style arrow {} nohead lw {:.3f} lc rgb '#000000'\n", cls,
                        kMaxLineWidth * cls / kWidthClasses);
  }
  int height = 420;
  if (slab.empty()) {
    body += "set label 1 'no contacts in the slab' at graph 0.5, 0.5 center\nplot NaN notitle\n";
  } else {
    const double margin = 1.0;
    body += fmt::format("set xrange [{:.4g}:{:.4g}]\nset yrange [{:.4g}:{:.4g}]\n", x_lo - margin,
                        x_hi + margin, z_lo - margin, z_hi + margin);
    body += fmt::format("plot '{}' using 1:2:3:4:5 with vectors arrowstyle variable\n", data);
    const double aspect = (z_hi - z_lo + 2 * margin) / std::max(1e-9, x_hi - x_lo + 2 * margin);
    height = std::clamp(static_cast<int>(150 + 860 * aspect), 320, 1100);
  }
  jobs.push_back({base, 1000, height, body});
  return FigureFile{base + ".png", base + ".svg",
                    fmt::format("{}: contact forces in a central x-z slab {:.2f} mm thick at "
                                "γ = {:.2f} % (paper Fig. 9); line width proportional to the "
                                "normal force (10 classes of fn / {:.4g} N, the run's largest "
                                "in the slab).",
                                run.label, sum.slab_thickness_mm, snap.gamma_pct, fn_max)};
}

// The rose of run k: every snapshot's strong contacts overlaid, each with its principal direction.
FigureFile add_rose_figure(const RunData& run, std::size_t k, const std::string& name,
                           const RunFigures& rf, const FigureOptions& options,
                           const std::filesystem::path& gp_dir, std::vector<PlotJob>& jobs) {
  auto data_path = [&](const std::string& file) { return (gp_dir / file).string(); };
  std::string body =
      "reset\nset encoding utf8\nset polar\nset angles degrees\nset size square\n"
      "unset border\nunset xtics\nunset ytics\nset grid rtics polar 30 lt 1 lw 0.5 lc rgb "
      "'#c8c8c8'\n"
      "set ttics 0,30 format '%g°'\nset key outside below center horizontal maxcols 2 samplen "
      "2\n";
  double r_max = 0.0;
  for (const ForceChainSummary& sum : rf.snapshots) {
    for (double p : sum.rose.percent) r_max = std::max(r_max, p);
  }
  r_max = r_max > 0.0 ? 1.1 * r_max : 1.0;
  body += fmt::format("set rrange [0:{:.4g}]\nset rtics format '%g %%'\n", r_max);
  body += fmt::format("set title {} noenhanced\n",
                      gnuplot_quote(fmt::format("{}: strong contacts (fn > mean), % per {:g}° bin",
                                                run.label, options.rose_bin_deg)));
  std::vector<std::string> plots;
  std::string caption = fmt::format(
      "{}: rose of the x-z orientations of the strong contacts (fn above the mean), angle from "
      "+x "
      "toward +z, folded to [0, 180) and drawn both ways; dashed: the principal direction of "
      "their "
      "fabric.",
      run.label);
  for (std::size_t s = 0; s < rf.snapshots.size(); ++s) {
    const Rose& rose = rf.snapshots[s].rose;
    const std::string outline = fmt::format("rose_{}_{}.dat", k, s);
    DataFile f(data_path(outline));
    f.line("# theta_deg percent (outline of the rose, both halves)");
    const std::size_t bins = rose.percent.size();
    for (std::size_t b = 0; b < 2 * bins; ++b) {
      const double t0 = b * rose.bin_deg, r = rose.percent[b % bins];
      f.line("{:.6g} {:.6g}", t0, r);
      f.line("{:.6g} {:.6g}", t0 + 0.5 * rose.bin_deg, r);
      f.line("{:.6g} {:.6g}", t0 + rose.bin_deg, r);
    }
    f.line("{:.6g} {:.6g}", 0.0, rose.percent.empty() ? 0.0 : rose.percent[0]);
    f.close();
    const std::string dir = fmt::format("rose_dir_{}_{}.dat", k, s);
    DataFile d(data_path(dir));
    d.line("# theta_deg r: the principal direction as a line through the centre");
    d.line("{:.6g} {:.6g}", rose.principal_deg, r_max);
    d.line("{:.6g} {:.6g}", rose.principal_deg + 180.0, r_max);
    d.close();
    const char* colour = run_colour(s);
    const double g = rf.snapshots[s].gamma_pct;
    plots.push_back(
        fmt::format("'{}' using 1:2 with filledcurves closed fs transparent solid 0.18 "
                    "lc rgb '{}' notitle",
                    outline, colour));
    plots.push_back(fmt::format(
        "'{}' using 1:2 with lines lw 2 lc rgb '{}' title {} noenhanced", outline, colour,
        gnuplot_quote(fmt::format("γ = {:.2f} % ({} strong)", g, rose.strong_count))));
    plots.push_back(
        fmt::format("'{}' using 1:2 with lines lw 1.5 dt 2 lc rgb '{}' title {} noenhanced", dir,
                    colour, gnuplot_quote(fmt::format("principal {:.0f}°", rose.principal_deg))));
    caption += fmt::format(
        " γ = {:.2f} %: {} strong contacts, principal direction {:.1f}°, "
        "anisotropy {:.3f}.",
        g, rose.strong_count, rose.principal_deg, rose.anisotropy);
  }
  body += "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
  const std::string base = "rose_" + name;
  jobs.push_back({base, 720, 760, body});
  return FigureFile{base + ".png", base + ".svg", caption};
}

}  // namespace

void add_chain_figures(const std::vector<RunData>& runs, const std::filesystem::path& gp_dir,
                       const FigureOptions& options, std::vector<PlotJob>& jobs, FigureSet& set) {
  std::map<std::string, int> slug_use;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunData& run = runs[k];
    RunFigures rf;
    std::string name = slug(run.case_id);
    if (slug_use[name]++ > 0) name += fmt::format("_{}", slug_use[name]);
    if (run.force_chains.empty()) {
      set.runs.push_back(std::move(rf));
      continue;
    }
    // One width scale per run, so the snapshots at 0 % and 4 % compare line for line.
    double fn_max = 0.0;
    const std::vector<std::vector<std::size_t>> slabs =
        summarise_snapshots(run, options, rf, fn_max);
    for (std::size_t s = 0; s < run.force_chains.size(); ++s) {
      rf.force_chains.push_back(
          add_chain_figure(run, k, s, name, slabs[s], rf.snapshots[s], fn_max, gp_dir, jobs));
    }
    rf.rose = add_rose_figure(run, k, name, rf, options, gp_dir, jobs);
    set.runs.push_back(std::move(rf));
  }
}

}  // namespace report::figure_parts
