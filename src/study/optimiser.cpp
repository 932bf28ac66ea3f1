#include "study/optimiser.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <stdexcept>

namespace study {

namespace {

// Local, derivative-free, bound-constrained: what suits few, expensive and somewhat noisy
// evaluations. BOBYQA builds a quadratic model from 2n+1 points; Nelder-Mead and Sbplx (Rowan's
// subplex) only rank the points, so noise disturbs them less; COBYLA fits linear models.
struct Algorithm {
  const char* name;
  nlopt_algorithm id;
};
constexpr Algorithm kAlgorithms[] = {
    {"LN_BOBYQA", NLOPT_LN_BOBYQA},
    {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD},
    {"LN_SBPLX", NLOPT_LN_SBPLX},
    {"LN_COBYLA", NLOPT_LN_COBYLA},
};

struct Context {
  const std::function<double(const std::vector<double>&)>* f;
  nlopt_opt opt;
  std::exception_ptr error;
  int calls = 0;
};

double objective(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms never ask for it
  auto* c = static_cast<Context*>(data);
  ++c->calls;
  try {
    return (*c->f)(std::vector<double>(u, u + n));
  } catch (...) {
    c->error = std::current_exception();
    nlopt_force_stop(c->opt);
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string reason(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "converged";
    case NLOPT_STOPVAL_REACHED:
      return "misfit target reached";
    case NLOPT_FTOL_REACHED:
      return "misfit no longer improving (ftol)";
    case NLOPT_XTOL_REACHED:
      return "steps below x_tolerance";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation budget spent";
    case NLOPT_MAXTIME_REACHED:
      return "time limit";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited (noise larger than the model's step)";
    case NLOPT_FORCED_STOP:
      return "stopped";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    default:
      return fmt::format("NLopt failure {}", static_cast<int>(r));
  }
}

}  // namespace

const std::vector<std::string>& optimiser_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Algorithm& a : kAlgorithms) v.push_back(a.name);
    return v;
  }();
  return names;
}

OptimiserResult minimise(const OptimiserSettings& s, const std::vector<double>& u0,
                         const std::function<double(const std::vector<double>&)>& f) {
  const Algorithm* algo = nullptr;
  for (const Algorithm& a : kAlgorithms) {
    if (s.algorithm == a.name) algo = &a;
  }
  if (!algo) throw std::invalid_argument("unknown optimiser " + s.algorithm);
  const unsigned n = static_cast<unsigned>(u0.size());
  nlopt_opt opt = nlopt_create(algo->id, n);
  if (!opt) throw std::runtime_error("NLopt could not create the optimiser " + s.algorithm);
  std::vector<double> lower(n, 0.0), upper(n, 1.0), step(n, s.initial_step);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_xtol_abs1(opt, s.x_tolerance);
  nlopt_set_maxeval(opt, std::max(1, s.max_evaluations));
  if (s.misfit_target) nlopt_set_stopval(opt, *s.misfit_target);
  Context ctx{&f, opt, nullptr, 0};
  nlopt_set_min_objective(opt, objective, &ctx);

  OptimiserResult result;
  result.u_best = u0;
  for (double& u : result.u_best) u = std::clamp(u, 0.0, 1.0);
  double fbest = 0.0;
  const nlopt_result r = nlopt_optimize(opt, result.u_best.data(), &fbest);
  nlopt_destroy(opt);
  if (ctx.error) std::rethrow_exception(ctx.error);
  result.f_best = fbest;
  result.evaluations = ctx.calls;
  result.stop_reason = reason(r);
  return result;
}

}  // namespace study
