// What `dssdem calibrate` leaves besides evaluations.csv: best.toml (the base case with the best
// parameters), calibration.json (the best point and how the search ended) and report/ (the best
// evaluation's runs over the lab curves, report.html, and the misfit and parameters against the
// evaluation number).
#pragma once

#include <string>
#include <vector>

#include "study/calibration_spec.hpp"
#include "study/evaluation_table.hpp"

namespace study {

void write_calibration_outputs(const CalibrationSpec& spec, const std::string& out_dir,
                               const std::vector<EvaluationRecord>& records,
                               const EvaluationRecord& best, const std::string& stop_reason,
                               int evaluations_asked, int evaluations_run);

}  // namespace study
