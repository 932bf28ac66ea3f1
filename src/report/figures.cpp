#include "report/figures.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "io/output_dir.hpp"
#include "report/gnuplot.hpp"

namespace report {

namespace fs = std::filesystem;

namespace {

// Okabe-Ito colours: distinct for colour-blind readers and in greyscale print.
constexpr const char* kRunColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                       "#E69F00", "#56B4E9", "#000000", "#999999"};
const char* run_colour(std::size_t k) {
  return kRunColours[k % std::size(kRunColours)];
}

constexpr int kWidthClasses = 10;      // force-chain line widths: fn / fn_max in 10 classes
constexpr double kMaxLineWidth = 3.0;  // the strongest class, gnuplot line width units

// A file name piece from a label: letters, digits, '.', '-' and '_' kept, others '_'.
std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    out += keep ? c : '_';
  }
  return out.empty() ? "run" : out;
}

std::string fmt_value(double v) {
  return std::isfinite(v) ? fmt::format("{:.8g}", v) : "NaN";
}

class DataFile {
 public:
  explicit DataFile(const std::string& path) : path_(path), f_(io::open_for_writing(path)) {}
  template <class... Args>
  void line(fmt::format_string<Args...> f, Args&&... args) {
    fmt::print(f_.get(), f, std::forward<Args>(args)...);
    std::fputc('\n', f_.get());
  }
  void close() {
    if (std::ferror(f_.get()) || std::fclose(f_.release()) != 0) {
      throw std::runtime_error(path_ + ": write failed (disk full?)");
    }
  }

 private:
  std::string path_;
  std::unique_ptr<std::FILE, io::FileCloser> f_;
};

// One figure's gnuplot commands, drawn twice: once to PNG and once to SVG.
struct PlotJob {
  std::string base;  // output name without extension
  int width, height;
  std::string body;
};

std::string terminal_block(const PlotJob& job) {
  std::string s;
  // pngcairo draws antialiased lines and UTF-8 text; Debian's gnuplot-nox has it, but the libgd
  // png terminal is taken where a build lacks cairo.
  s += fmt::format("set terminal @png_terminal size {},{} enhanced font 'Sans,12'\n", job.width,
                   job.height);
  s += fmt::format("set output '../{}.png'\n", job.base);
  s += job.body;
  s += "unset output\n";
  s += fmt::format("set terminal svg size {},{} enhanced font 'Sans,12' background '#ffffff'\n",
                   job.width, job.height);
  s += fmt::format("set output '../{}.svg'\n", job.base);
  s += job.body;
  s += "unset output\n\n";
  return s;
}

// The common frame of a curve-vs-strain figure, as in the paper's Figs. 5-8.
std::string strain_axes(const std::string& ylabel) {
  return "reset\nset encoding utf8\nset datafile missing 'NaN'\n"
         "set xlabel \"Shear strain, γ_{xz} (%)\"\n"
         "set ylabel \"" +
         ylabel +
         "\"\n"
         "set grid lc rgb '#dddddd'\n"
         // Below the axes, the legend never hides a curve, whatever shape the curves take.
         "set key outside below center horizontal box lc rgb '#bbbbbb' samplen 3 spacing 1.1\n"
         "set xrange [0:*]\nset autoscale xfixmax\nset mxtics 2\nset mytics 2\n";
}

struct CurveFigure {
  std::string base, ylabel, caption;
  std::string extra;           // e.g. a y range
  int run_column, lab_column;  // data column of the y value; lab_column 0: no lab data
  int run_second_column = 0;   // a second dashed curve per run (k from the sphere)
  std::string first_suffix, second_suffix;
};

// The figures of the constant-volume and cyclic modes, for the runs that have them: the stress
// path (tau against sigma'_zz), r_u against strain (constant volume, monotonic), the hysteresis
// loops (tau against gamma) and r_u and gamma against the number of cycles (cyclic).
void add_mode_figures(const std::vector<RunData>& runs, const fs::path& gp_dir,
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

}  // namespace

FigureSet draw_figures(const std::vector<RunData>& runs, const std::vector<results::LabTest>& labs,
                       const std::string& out_dir, const FigureOptions& options) {
  const fs::path gp_dir = fs::path(out_dir) / "gnuplot";
  std::error_code ec;
  fs::create_directories(gp_dir, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("{}: cannot create the folder: {}", gp_dir.string(), ec.message()));
  auto data_path = [&](const std::string& name) { return (gp_dir / name).string(); };

  FigureSet set;
  std::vector<PlotJob> jobs;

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

  add_mode_figures(runs, gp_dir, options, jobs, set);

  // --- force chains and roses, per run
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
    std::vector<std::vector<std::size_t>> slabs;
    double fn_max = 0.0;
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
      for (std::size_t i : slabs.back())
        sum.max_fn_N = std::max(sum.max_fn_N, snap.contacts[i].fn_N);
      sum.rose = strong_contact_rose(snap.contacts, options.rose_bin_deg);
      fn_max = std::max(fn_max, sum.max_fn_N);
      rf.snapshots.push_back(sum);
    }
    for (std::size_t s = 0; s < run.force_chains.size(); ++s) {
      const ForceChainSnapshot& snap = run.force_chains[s];
      const ForceChainSummary& sum = rf.snapshots[s];
      const std::string data = fmt::format("chains_{}_{}.dat", k, s);
      DataFile f(data_path(data));
      f.line("# {} at gamma = {:.2f} %: contacts in the slab |y - y_mid| < {:.3f} mm", run.label,
             snap.gamma_pct, 0.5 * sum.slab_thickness_mm);
      f.line("# x1_mm z1_mm dx_mm dz_mm width_class fn_N");
      double x_lo = 1e300, x_hi = -1e300, z_lo = 1e300, z_hi = -1e300;
      for (std::size_t i : slabs[s]) {
        const results::ForceChainContact& c = snap.contacts[i];
        const int cls =
            fn_max > 0.0 ? std::clamp(static_cast<int>(std::ceil(kWidthClasses * c.fn_N / fn_max)),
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
      body += fmt::format(
          "set title {} noenhanced\n",
          gnuplot_quote(fmt::format("{}   γ = {:.2f} %   {} contacts in a {:.2f} mm slab, "
                                    "max fn = {:.4g} N",
                                    run.label, snap.gamma_pct, sum.slab_contacts,
                                    sum.slab_thickness_mm, sum.max_fn_N)));
      for (int cls = 1; cls <= kWidthClasses; ++cls) {
        body += fmt::format("set style arrow {} nohead lw {:.3f} lc rgb '#000000'\n", cls,
                            kMaxLineWidth * cls / kWidthClasses);
      }
      int height = 420;
      if (slabs[s].empty()) {
        body +=
            "set label 1 'no contacts in the slab' at graph 0.5, 0.5 center\nplot NaN notitle\n";
      } else {
        const double margin = 1.0;
        body += fmt::format("set xrange [{:.4g}:{:.4g}]\nset yrange [{:.4g}:{:.4g}]\n",
                            x_lo - margin, x_hi + margin, z_lo - margin, z_hi + margin);
        body += fmt::format("plot '{}' using 1:2:3:4:5 with vectors arrowstyle variable\n", data);
        const double aspect = (z_hi - z_lo + 2 * margin) / std::max(1e-9, x_hi - x_lo + 2 * margin);
        height = std::clamp(static_cast<int>(150 + 860 * aspect), 320, 1100);
      }
      jobs.push_back({base, 1000, height, body});
      rf.force_chains.push_back(
          {base + ".png", base + ".svg",
           fmt::format("{}: contact forces in a central x-z slab {:.2f} mm thick at "
                       "γ = {:.2f} % (paper Fig. 9); line width proportional to the "
                       "normal force (10 classes of fn / {:.4g} N, the run's largest "
                       "in the slab).",
                       run.label, sum.slab_thickness_mm, snap.gamma_pct, fn_max)});
    }

    // Rose: every snapshot's strong contacts overlaid, each with its principal direction.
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
    body +=
        fmt::format("set title {} noenhanced\n",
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
    rf.rose = FigureFile{base + ".png", base + ".svg", caption};
    set.runs.push_back(std::move(rf));
  }

  // --- one script, one gnuplot process
  {
    DataFile script(data_path("figures.gp"));
    script.line(
        "# dssdem report: the figures of {}; rerun with `gnuplot figures.gp` from this folder.",
        out_dir);
    script.line("png_terminal = strstrt(GPVAL_TERMINALS, 'pngcairo') > 0 ? 'pngcairo' : 'png'");
    for (const PlotJob& job : jobs) script.line("{}", terminal_block(job));
    script.close();
  }
  run_gnuplot(gp_dir.string(), "figures.gp");
  return set;
}

}  // namespace report
