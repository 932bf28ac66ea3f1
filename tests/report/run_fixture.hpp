// A synthetic results folder in the shape of a dssdem run's (history.csv, written through
// dss/sample.hpp's schema, summary.json, case.toml, forcechains/*.csv) for the report tests. Every
// number is made up from smooth formulas and the summary says version "synthetic-fixture": it is no
// simulation.
#pragma once

#include <string>
#include <vector>

namespace test_fixture {

struct SyntheticRun {
  std::string case_id = "K5e5-F0.2-100-D-M";  // a paper ID, so the page shows Table 2 beside it
  double sigma_zz_kPa = 100.0;
  double stiffness_N_per_m = 5.0e5;
  double friction = 0.2;
  int shear_rows = 400;  // gamma from 0 to gamma_max_pct
  double gamma_max_pct = 10.0;
  // Multiplies the stress ratio and eps_v: runs of one case that differ as seeds do.
  double response_scale = 1.0;
  std::vector<double> chain_strains_pct = {0.0, 4.0};
  bool write_summary = true;
  // false: a history.csv as written before the direction columns (sigma1_angle_deg,
  // fabric_angle_deg) were added at its end.
  bool angle_columns = true;
};

// Writes the folder (created if needed).
void write_synthetic_run(const std::string& dir, const SyntheticRun& spec = {});

// The synthetic stress ratio at a strain, for response_scale 1 (the history multiplies it).
double synthetic_stress_ratio(double gamma_pct);

// The synthetic direction of the major principal stress at a strain, degrees from +z toward -x (0
// at 0 %, turning toward 45); the history's fabric direction is synthetic_chain_direction_deg
// less 90.
double synthetic_sigma1_angle_deg(double gamma_pct);

// The synthetic strong-chain direction at a strain, degrees from +x (90 at 0 %, tilting toward
// 135 as gamma grows), which the rose must recover.
double synthetic_chain_direction_deg(double gamma_pct);

}  // namespace test_fixture
