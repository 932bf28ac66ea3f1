// Derivative-free minimisation with NLopt (Debian's libnlopt-dev) over the unit box: calibrate
// maps each parameter's range (linear or log) onto [0, 1], so one step size and one tolerance
// suit stiffnesses of 1e5 N/m and frictions of 0.2 alike.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace study {

struct OptimiserSettings {
  std::string algorithm = "LN_BOBYQA";  // one of optimiser_names()
  int max_evaluations = 20;
  double initial_step = 0.25;           // in unit-box coordinates
  double x_tolerance = 0.01;            // in unit-box coordinates
  std::optional<double> misfit_target;  // stop at or below it
};

struct OptimiserResult {
  std::vector<double> u_best;
  double f_best = 0.0;
  int evaluations = 0;
  std::string stop_reason;  // NLopt's reason, in words
};

// Minimises f from u0 (each coordinate in [0, 1]); f is called one point at a time. An exception
// thrown by f stops the optimiser and is rethrown.
OptimiserResult minimise(const OptimiserSettings& settings, const std::vector<double>& u0,
                         const std::function<double(const std::vector<double>&)>& f);

// The algorithms offered: NLopt's local derivative-free ones.
const std::vector<std::string>& optimiser_names();

}  // namespace study
