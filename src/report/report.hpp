// make_report: the whole of `dssdem report` — read the runs and lab files, draw the figures,
// write report.html — as a library call, so tests and `run` can use it without the CLI.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace report {

struct ReportOptions {
  // At least one; each a results folder of dssdem run, or a seed group (run_data.hpp).
  std::vector<std::string> run_dirs;
  std::vector<std::string> lab_files;
  std::string out_dir;  // empty: default_report_dir(run_dirs)
  std::optional<double> slab_thickness_mm;
  std::string version;  // for the page; empty: this build's version
};

struct ReportResult {
  std::string out_dir;
  std::string html_path;
  std::vector<std::string> figures;  // PNG and SVG paths written
};

// The first folder's figures/ for one run; report/ in the current folder for several.
std::string default_report_dir(const std::vector<std::string>& run_dirs);

// Bad input (a folder that is neither a run nor a seed group, a broken history or lab file) throws
// io::InputError before anything is written; a gnuplot failure throws PlotError.
ReportResult make_report(const ReportOptions& options);

}  // namespace report
