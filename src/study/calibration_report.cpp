#include "study/calibration_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "report/gnuplot.hpp"
#include "report/report.hpp"
#include "results/run_outputs.hpp"
#include "study/case_variant.hpp"
#include "study/evaluation_table.hpp"

namespace study {

namespace fs = std::filesystem;

namespace {

std::string best_case_text(const CalibrationSpec& spec, const EvaluationRecord& best) {
  std::vector<CaseEdit> edits;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    for (const std::string& key : spec.parameters[k].keys) edits.push_back({key, best.x[k]});
  }
  edits.push_back({"id", spec.base_id + "-calibrated"});
  std::string head = fmt::format(
      "# {}: {} with the parameters of `dssdem calibrate {}`, evaluation {} (misfit {:.6g}, at "
      "scale {} to {} % strain; see calibration.json and evaluations.csv).\n",
      spec.base_id + "-calibrated", spec.base_case, spec.file, best.index, best.misfit,
      spec.scale ? fmt::format("{}", *spec.scale) : std::string("1"), spec.gamma_max_pct);
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    head += fmt::format("#   {} = {:.10g}  (sets {})\n", spec.parameters[k].name, best.x[k],
                        fmt::join(spec.parameters[k].keys, ", "));
  }
  return head + edit_case(spec.base_case_text, spec.base_case_path, edits);
}

// The misfit (log scale) and each parameter against the evaluation number, one panel each.
void draw_progress(const CalibrationSpec& spec, const std::string& report_dir,
                   const std::vector<EvaluationRecord>& records) {
  const fs::path gp = fs::path(report_dir) / "gnuplot";
  fs::create_directories(gp);
  std::vector<EvaluationRecord> rows = records;
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.index < b.index; });
  std::string data = "# evaluation misfit(NaN: failed) best_so_far parameters...\n";
  double best = INFINITY;
  for (const EvaluationRecord& r : rows) {
    if (r.status == "ok") best = std::min(best, r.misfit);
    data += fmt::format("{} {} {}", r.index,
                        r.status == "ok" ? fmt::format("{:.10g}", r.misfit) : "NaN",
                        std::isfinite(best) ? fmt::format("{:.10g}", best) : "NaN");
    for (double v : r.x) data += fmt::format(" {:.10g}", v);
    data += "\n";
  }
  io::write_file_atomically((gp / "calibration.dat").string(), data);
  const std::size_t panels = 1 + spec.parameters.size();
  const int height = static_cast<int>(260 * panels);
  std::string body =
      "reset\nset encoding utf8\nset datafile missing 'NaN'\nset grid lc rgb '#dddddd'\n";
  body += fmt::format("set multiplot layout {},1\n", panels);
  body +=
      "set logscale y\nset ylabel 'misfit'\nset xlabel 'evaluation'\nset key top right\n"
      "plot 'calibration.dat' using 1:2 with points pt 7 ps 0.8 lc rgb '#0072B2' title "
      "'evaluation', "
      "'' using 1:3 with steps lw 2 lc rgb '#D55E00' title 'best so far'\n"
      "unset logscale y\n";
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const Parameter& p = spec.parameters[k];
    body += fmt::format("set ylabel {} noenhanced\n", report::gnuplot_quote(p.name));
    body += p.log_scale ? "set logscale y\n" : "unset logscale y\n";
    body += fmt::format("set yrange [{}:{}]\n", p.min, p.max);
    body += fmt::format(
        "plot 'calibration.dat' using 1:{} with linespoints pt 7 ps 0.8 lc rgb '#009E73' notitle\n",
        4 + k);
    body += "set autoscale y\n";
  }
  body += "unset multiplot\n";
  std::string script =
      "png_terminal = strstrt(GPVAL_TERMINALS, 'pngcairo') > 0 ? 'pngcairo' : 'png'\n";
  script += fmt::format(
      "set terminal @png_terminal size 800,{} enhanced font 'Sans,11'\nset output "
      "'../calibration_progress.png'\n",
      height);
  script += body + "unset output\n";
  script += fmt::format(
      "set terminal svg size 800,{} enhanced font 'Sans,11' background '#ffffff'\nset output "
      "'../calibration_progress.svg'\n",
      height);
  script += body + "unset output\n";
  io::write_file_atomically((gp / "calibration.gp").string(), script);
  report::run_gnuplot(gp.string(), "calibration.gp");
}

}  // namespace

void write_calibration_outputs(const CalibrationSpec& spec, const std::string& out,
                               const std::vector<EvaluationRecord>& records,
                               const EvaluationRecord& best, const std::string& stop_reason,
                               int evaluations_asked, int evaluations_run) {
  io::write_file_atomically(out + "/best.toml", best_case_text(spec, best));

  nlohmann::json j;
  j["spec"] = spec.file;
  j["base_case"] = spec.base_case;
  j["algorithm"] = spec.optimiser.algorithm;
  j["stop_reason"] = stop_reason;
  j["evaluations_in_table"] = records.size();
  j["evaluations_asked_this_time"] = evaluations_asked;
  j["evaluations_run_this_time"] = evaluations_run;
  j["best_evaluation"] = best.index;
  j["best_misfit"] = best.misfit;
  j["best_dir"] = best.dir;
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    params[spec.parameters[k].name] = best.x[k];
  j["best_parameters"] = params;
  nlohmann::json labs = nlohmann::json::object();
  for (std::size_t l = 0; l < spec.labs.size(); ++l) {
    labs[spec.labs[l].test.test_id] = {{"misfit", best.lab_terms[kTermsPerLab * l]},
                                       {"stress_ratio_rms", best.lab_terms[kTermsPerLab * l + 1]},
                                       {"eps_v_rms_pct", best.lab_terms[kTermsPerLab * l + 2]},
                                       {"e_c_run", best.lab_terms[kTermsPerLab * l + 3]},
                                       {"modulus_rel_error", best.lab_terms[kTermsPerLab * l + 4]},
                                       {"e_c_lab", spec.labs[l].test.e_c}};
  }
  j["best_by_lab_test"] = labs;
  io::write_file_atomically(out + "/calibration.json", j.dump(2) + "\n");

  // The figures: a missing gnuplot costs the figures, not the results.
  const std::string report_dir = out + "/report";
  try {
    report::ReportOptions ro;
    for (const LabEntry& lab : spec.labs) {
      ro.run_dirs.push_back(
          fmt::format("{}/{}/{}-s{}", out, best.dir, lab.test.test_id, spec.seeds.front()));
      ro.lab_files.push_back(lab.path);
    }
    ro.out_dir = report_dir;
    report::make_report(ro);
    draw_progress(spec, report_dir, records);
  } catch (const std::exception& e) {
    fmt::print(stderr, "calibrate: warning: the report could not be drawn: {}\n", e.what());
  }
  std::string values;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    values += fmt::format("{}{} = {:.6g}", k ? ", " : "", spec.parameters[k].name, best.x[k]);
  }
  fmt::print(stderr,
             "calibrate: best: evaluation {} with {} (misfit {:.5g}); case in {}/best.toml, "
             "table in {}/evaluations.csv, report in {}/report.html\n",
             best.index, values, best.misfit, out, out, report_dir);
}

}  // namespace study
