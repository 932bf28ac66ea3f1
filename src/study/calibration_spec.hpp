// CalibrationSpec: what `dssdem calibrate SPEC.toml` fits, against what, and how (the keys, units,
// defaults and bounds are documented in docs/CALIBRATION.md and read in calibration_spec.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results/lab_data.hpp"

namespace study {

// One parameter to fit: the case keys it sets (all to the same value, e.g. the ball and the wall
// stiffness), its bounds and start, and whether the optimiser moves it on a log scale.
struct Parameter {
  std::string name;               // column of the evaluations table; default: the first key
  std::vector<std::string> keys;  // dotted case keys, e.g. "contact.friction"
  double min = 0.0, max = 0.0, start = 0.0;
  bool log_scale = false;
};

struct LabEntry {
  std::string file;  // as given, relative to the spec's folder
  std::string path;  // resolved
  double weight = 1.0;
  results::LabTest test;
};

// Misfit of one run against one lab test (docs/CALIBRATION.md):
//   J = w_R (RMS_R / s_R)^2 + w_v (RMS_v / s_v)^2 + w_e ((e_c,sim - e_c,lab) / s_e)^2
//       + w_G (E_G / s_G)^2
// with RMS_R and RMS_v the root-mean-square differences of stress ratio and volumetric strain at
// the lab readings' strains, and E_G the relative error of the secant modulus at the lab's first
// reading (its smallest strain above 0, up to modulus_gamma_max_pct); each scale is the error that
// counts as much as one unit of misfit.
struct MisfitSpec {
  double stress_ratio_weight = 1.0;
  double stress_ratio_scale = 0.05;
  // The small-strain term: the curves past the first few tenths of a percent hardly tell a stiffer
  // K from a lower F (docs/CALIBRATION.md, "Why a modulus term"), the initial slope does.
  double modulus_weight = 1.0;
  double modulus_scale = 0.2;           // relative error counting one unit
  double modulus_gamma_max_pct = 0.05;  // no term when the first reading lies beyond this strain
  double eps_v_weight = 1.0;
  double eps_v_scale_pct = 0.5;
  double e_c_weight = 1.0;
  double e_c_scale = 0.02;
  std::string e_c_from =
      "global";                // "global" (the specimen's) or "sphere" (the measurement sphere's)
  double gamma_min_pct = 0.0;  // lab readings below this strain are left out
  double failure_misfit = 100.0;  // what a failed evaluation counts as for the optimiser
};

struct OptimiserSpec {
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 30;       // in all, the initial design included
  int initial_design_points = 0;  // evaluated together, in parallel, before the optimiser
  std::uint64_t design_seed = 1;
  double initial_step = 0.25;           // first step, as a fraction of each parameter's range
  double x_tolerance = 0.01;            // stop when a step moves less (fraction of the range)
  std::optional<double> misfit_target;  // stop once a misfit this small is found
};

struct CalibrationSpec {
  std::string file;            // the spec file, for messages
  std::string base_case;       // as given
  std::string base_case_path;  // resolved
  std::string base_case_text;
  std::string base_id;
  std::optional<double> scale;             // --scale of every run
  double gamma_max_pct = 0.0;              // final strain of every run
  std::vector<std::uint64_t> seeds = {1};  // specimens per evaluation (the misfit is their mean)
  std::vector<LabEntry> labs;
  std::vector<Parameter> parameters;
  MisfitSpec misfit;
  OptimiserSpec optimiser;
};

// Reads and checks the spec, its base case and its lab files, and checks that the case is valid at
// every corner of the parameters' box (so no run fails on bad input later). Throws io::InputError
// naming the file, the line, the key, what was found and what was expected.
CalibrationSpec read_calibration_spec(const std::string& path);

// The optimiser names the spec accepts.
const std::vector<std::string>& optimiser_names();

}  // namespace study
