// report.html: one self-contained page (styles inline, figures as base64 data URIs) with the case
// table beside the paper's Tables 1 and 2, the figures and the run metadata.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "report/figures.hpp"
#include "report/run_data.hpp"
#include "results/lab_data.hpp"

namespace report {

struct PageInputs {
  std::vector<RunData> runs;  // a seed group's first seed among them
  std::vector<SeedGroup> groups;
  std::vector<results::LabTest> labs;
  FigureSet figures;
  std::string out_dir;    // where the figures are, and where the page goes
  std::string generated;  // date and time of the report, local
  std::string version;    // dssdem's
};

// Writes `out_dir`/report.html; reads each figure's PNG to embed it.
void write_report_html(const PageInputs& page, const std::string& path);

// Text made safe for HTML element content and attribute values.
std::string html_escape(std::string_view text);

// RFC 4648 base64, with padding.
std::string base64_encode(std::string_view bytes);

}  // namespace report
