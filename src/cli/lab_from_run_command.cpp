// `dssdem lab-from-run RUN_DIR --out FILE.csv`: a run's shear stage as a lab-data file
// (docs/LAB-DATA.md), for twin experiments: calibrate against curves made with known parameters
// to see what a fit recovers (docs/CALIBRATION.md).
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <memory>

#include "cli/verbs.hpp"
#include "io/input_error.hpp"
#include "report/run_data.hpp"
#include "results/run_outputs.hpp"

namespace cli {

namespace {

struct LabFromRunOptions {
  std::string run_dir;
  std::string out_file;
  std::string test_id;     // default: the run's case id
  double every_pct = 0.1;  // one reading per this much strain
};

// A value as the shortest text that reads back to the same double.
std::string exact(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : std::string();
}

int run_lab_from_run(const LabFromRunOptions& o) {
  if (!(o.every_pct > 0.0)) {
    throw io::InputError(
        fmt::format("--every-pct: found {}, expected a strain interval > 0 (%)", o.every_pct));
  }
  const report::RunData d = report::read_run(o.run_dir);
  const std::optional<double> e_c = d.summary_number("e_c_global");
  if (!e_c)
    throw io::InputError(
        o.run_dir + "/summary.json: no e_c_global, expected a run that finished consolidating");
  if (d.shear.empty())
    throw io::InputError(o.run_dir +
                         "/history.csv: no shear-stage rows, expected a run that sheared");
  // The consolidation target, as the case gave it: calibrate consolidates its runs to a lab test's
  // sigma_zz_c_kPa, so a twin experiment's runs then match this one's exactly.
  double sigma_kPa = 0.0;
  try {
    const toml::table t = toml::parse(d.case_toml, o.run_dir + "/case.toml");
    sigma_kPa = t["consolidation"]["sigma_zz_kPa"].value<double>().value_or(0.0);
  } catch (const toml::parse_error&) {
    sigma_kPa = 0.0;
  }
  if (!(sigma_kPa > 0.0))
    throw io::InputError(
        o.run_dir +
        "/case.toml: no [consolidation] sigma_zz_kPa, expected a dssdem results folder");
  std::string text = fmt::format(
      "# dssdem lab DSS test (format: docs/LAB-DATA.md)\n# test_id = {}\n# e_c = {}\n# "
      "sigma_zz_c_kPa = {}\n"
      "# source = synthetic: the shear stage of the dssdem run in {} (e_c: the whole specimen's)\n"
      "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n",
      o.test_id.empty() ? d.case_id : o.test_id, exact(*e_c), exact(sigma_kPa), o.run_dir);
  // One reading at (or just past) each multiple of every_pct from the first sample, on a fixed
  // grid so that the samples' rounding in strain does not drift the readings; and the last sample.
  const double first = d.shear.front().gamma_pct;
  double next = first;
  std::size_t rows = 0;
  for (std::size_t k = 0; k < d.shear.size(); ++k) {
    const report::ShearSample& s = d.shear[k];
    const bool last = k + 1 == d.shear.size();
    if (s.gamma_pct < next - 0.01 * o.every_pct && !last) continue;
    if (!std::isfinite(s.gamma_pct) || !std::isfinite(s.tau_xz_kPa)) continue;
    text += fmt::format("{},{},{},{}\n", exact(s.gamma_pct), exact(s.tau_xz_kPa),
                        exact(s.sigma_zz_kPa), exact(s.eps_v_pct));
    next = first + (std::floor((s.gamma_pct - first) / o.every_pct + 0.5) + 1.0) * o.every_pct;
    ++rows;
  }
  io::write_file_atomically(o.out_file, text);
  fmt::print(stderr, "lab-from-run: {} readings from {} to {} % strain in {}\n", rows,
             d.shear.front().gamma_pct, d.shear.back().gamma_pct, o.out_file);
  return 0;
}

}  // namespace

Verb add_lab_from_run_verb(CLI::App& app, CommonOptions&) {
  auto o = std::make_shared<LabFromRunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "lab-from-run", "Write a run's shear stage as a lab-data file (twin experiments)");
  cmd->add_option("RUN_DIR", o->run_dir, "Results folder of a dssdem run")->required();
  cmd->add_option("--out", o->out_file, "Lab-data CSV file to write")->required();
  cmd->add_option("--test-id", o->test_id, "The lab test's ID (default: the run's case id)");
  cmd->add_option("--every-pct", o->every_pct,
                  "One reading per this much shear strain, % (default 0.1)");
  return {cmd, [o] { return run_lab_from_run(*o); },
          "dssdem lab-from-run results/ref --out ref.csv"};
}

}  // namespace cli
