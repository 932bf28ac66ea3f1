// The seed-band figures: for each seed group (the runs of one case over seeds, from dssdem sweep
// --seeds), the stress ratio and the volumetric strain against shear strain, drawn as the mean
// over the seeds and the shaded range from the smallest to the largest seed's value.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <string>
#include <vector>

#include "report/figure_parts.hpp"
#include "report/gnuplot.hpp"
#include "report/seed_band.hpp"

namespace report::figure_parts {

namespace {

struct BandQuantity {
  const char* base;  // the figure's file name, without extension
  const char* name;  // in the data file's name
  double ShearSample::*value;
  const char* ylabel;
  const char* extra;  // e.g. a y range
  const char* caption;
};

constexpr BandQuantity kQuantities[] = {
    {"seed-band-stress-ratio", "stress_ratio", &ShearSample::stress_ratio,
     "Stress ratio, τ_{xz}/σ'_{zz}", "set yrange [0:*]\n",
     "Spread over the seeds: stress ratio τ_xz/σ'_zz against shear strain, the mean over each "
     "seed group's runs (line) and the range from the smallest to the largest seed's value "
     "(shaded)."},
    {"seed-band-volumetric", "eps_v", &ShearSample::eps_v_pct,
     "Volumetric strain, ε_v (%)  (contraction +)", "",
     "Spread over the seeds: volumetric strain ε_v (contraction positive) against shear strain, "
     "the mean over each seed group's runs (line) and the min–max range (shaded)."},
};

constexpr std::size_t kGridPoints = 200;

}  // namespace

void add_seed_band_figures(const std::vector<SeedGroup>& groups,
                           const std::filesystem::path& gp_dir, std::vector<PlotJob>& jobs,
                           FigureSet& set) {
  for (const BandQuantity& q : kQuantities) {
    std::vector<std::string> plots;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const SeedGroup& group = groups[g];
      std::vector<Curve> curves;
      for (const RunData& r : group.runs) {
        // A cyclic run goes back and forth in strain: a mean at each strain means nothing there.
        if (r.shear.empty() || r.shear_mode == dss::ShearMode::cyclic) continue;
        Curve c;
        for (const ShearSample& s : r.shear) {
          c.x.push_back(s.gamma_pct);
          c.y.push_back(s.*q.value);
        }
        curves.push_back(std::move(c));
      }
      const Band band = seed_band(curves, kGridPoints);
      if (band.x.empty()) continue;
      const std::string file = fmt::format("band{}_{}.dat", g, q.name);
      DataFile f((gp_dir / file).string());
      f.line("# {}: {} over {} seed runs of {}, on a common strain grid", group.label, q.name,
             band.curves, group.dir);
      f.line("# gamma_pct mean sd min max");
      for (std::size_t i = 0; i < band.x.size(); ++i) {
        f.line("{} {} {} {} {}", fmt_value(band.x[i]), fmt_value(band.mean[i]),
               fmt_value(band.sd[i]), fmt_value(band.min[i]), fmt_value(band.max[i]));
      }
      f.close();
      const char* colour = run_colour(group.run_index);
      // The band first, so that the mean line is drawn over it.
      plots.push_back(fmt::format(
          "'{}' using 1:4:5 with filledcurves fs transparent solid 0.25 noborder lc rgb '{}' "
          "title {} noenhanced",
          file, colour, gnuplot_quote(group.label + " min–max")));
      plots.push_back(fmt::format(
          "'{}' using 1:2 with lines lw 2 lc rgb '{}' title {} noenhanced", file, colour,
          gnuplot_quote(fmt::format("{} mean of {} seed{}", group.label, band.curves,
                                    band.curves == 1 ? "" : "s"))));
    }
    if (plots.empty()) continue;  // no group with monotonic shear data: no figure
    jobs.push_back({q.base, 800, 600,
                    strain_axes(q.ylabel) + q.extra + "plot " +
                        fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n"});
    set.curves.push_back(
        {std::string(q.base) + ".png", std::string(q.base) + ".svg",
         fmt::format("{} Each run is interpolated linearly onto {} strains over the range that "
                     "all the group's seeds reached.",
                     q.caption, kGridPoints)});
  }
}

}  // namespace report::figure_parts
