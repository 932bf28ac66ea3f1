// The calibration loop of `dssdem calibrate`: an initial design evaluated as one parallel batch
// (optional), then a derivative-free local optimiser (NLopt) from the best point so far; each
// evaluation runs one case per lab test and seed, those runs in parallel. Every finished
// evaluation goes into evaluations.csv, and a rerun replays the optimiser against that table, so
// nothing already evaluated is run again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/calibration_spec.hpp"
#include "study/run_pool.hpp"

namespace study {

struct CalibrationOptions {
  std::string out_dir;
  bool force = false;  // start over in a folder that holds another calibration (or anything else)
};

// Runs the calibration; returns the exit code (0, or 3 when no evaluation completed).
int calibrate(const CalibrationSpec& spec, const CalibrationOptions& options, RunPool& pool);

// The case of one run: the base case with the parameters at x, the lab test's consolidation
// stress, the seed, the id, and no snapshots (calibration reads only history and summary).
std::string run_case_text(const CalibrationSpec& spec, const std::vector<double>& x,
                          const LabEntry& lab, std::uint64_t seed, const std::string& id);

// The corners of the parameters' box (all of them up to 6 parameters, else each parameter's ends
// with the others at their starts), with the start point first: calibrate checks the case at each.
std::vector<std::vector<double>> box_check_points(const CalibrationSpec& spec);

}  // namespace study
