// The misfit of one run against one lab test (docs/CALIBRATION.md, "Misfit"): the run's stress
// ratio and volumetric strain, interpolated linearly in strain at each lab reading, and its void
// ratio at the end of consolidation.
#pragma once

#include <cstddef>
#include <vector>

#include "report/run_data.hpp"
#include "results/lab_data.hpp"
#include "study/calibration_spec.hpp"

namespace study {

struct RunMisfit {
  std::size_t stress_ratio_points = 0;  // lab readings compared
  std::size_t eps_v_points = 0;
  double stress_ratio_rms = 0.0;  // RMS difference, dimensionless (0 when no points)
  double eps_v_rms_pct = 0.0;     // RMS difference, % (0 when no points)
  double e_c_run = 0.0;           // the run's void ratio at the end of consolidation
  // The secant modulus at the lab's first reading: (run's stress ratio / lab's) - 1 at that strain
  // (the stress ratio over the strain is the modulus over sigma'); 0 and left out of J when the lab
  // test has no reading in (0, modulus_gamma_max_pct] or the run does not reach it.
  double modulus_rel_error = 0.0;
  double modulus_gamma_pct = 0.0;  // the strain it was taken at (0: no term)
  double value = 0.0;              // J (calibration_spec.hpp)
};

// `shear` is the run's shear stage in increasing strain; `e_c_run` its e_c (global or sphere, as
// the spec says). Readings below misfit.gamma_min_pct, or beyond the run's last strain, are left
// out of the RMS terms, as are readings whose value is not measured; the modulus term ignores
// gamma_min_pct (it is about the smallest strains).
RunMisfit run_misfit(const results::LabTest& lab, const std::vector<report::ShearSample>& shear,
                     double e_c_run, const MisfitSpec& misfit);

}  // namespace study
