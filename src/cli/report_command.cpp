// `dssdem report DIR... [--lab FILE]... [--out DIR] [--slab-mm T]`: the paper's figures and an
// HTML page from one or several results folders or seed groups (docs/REPORT.md).
#include <fmt/format.h>

#include <memory>

#include "cli/verbs.hpp"
#include "io/input_error.hpp"
#include "report/report.hpp"

namespace cli {

Verb add_report_verb(CLI::App& app, CommonOptions&) {
  auto options = std::make_shared<report::ReportOptions>();
  auto slab_mm = std::make_shared<double>(0.0);
  CLI::App* cmd = app.add_subcommand(
      "report", "Draw the paper's figures (PNG, SVG) and report.html from results folders");
  cmd->add_option("DIR", options->run_dirs,
                  "Results folders of dssdem run, overlaid in every figure; a folder of seed-<N> "
                  "runs (dssdem sweep --seeds) adds the band over its seeds")
      ->required();
  // One file per --lab (repeat it), so that a folder after it is still a DIR.
  cmd->add_option("--lab", options->lab_files,
                  "Lab DSS test file to overlay (docs/LAB-DATA.md); repeat for more")
      ->allow_extra_args(false);
  cmd->add_option("--out", options->out_dir,
                  "Report folder (default: DIR/figures for one run, ./report for several)");
  CLI::Option* slab =
      cmd->add_option("--slab-mm", *slab_mm,
                      "Thickness of the force-chain cross-section, mm (default: one "
                      "mean contact branch length, about a ball diameter)");
  return {cmd,
          [options, slab_mm, slab] {
            if (slab->count() > 0) options->slab_thickness_mm = *slab_mm;
            try {
              const report::ReportResult r = report::make_report(*options);
              fmt::print(stderr, "report: {} figures (PNG and SVG) and {}\n", r.figures.size() / 2,
                         r.html_path);
              return 0;
            } catch (const io::InputError&) {
              throw;  // bad input: main() reports it with exit code 2
            } catch (const std::exception& e) {
              // gnuplot missing or failing, a folder not writable: the report, not a simulation,
              // failed, so say that here rather than in main()'s generic message.
              fmt::print(stderr, "dssdem: report failed: {}\n", e.what());
              return 3;
            }
          },
          "dssdem report results/ref"};
}

}  // namespace cli
