/// @file nlopt_adapter.cpp
#include "motomu/identification/nlopt_adapter.hpp"

#include <cstddef>
#include <exception>
#include <nlopt.hpp>
#include <stdexcept>

namespace motomu::identification {

namespace {

/// NLopt's algorithm of each NloptAlgorithm, in the enum's order.
constexpr nlopt::algorithm kAlgorithms[] = {
    nlopt::LN_BOBYQA, nlopt::LN_NELDERMEAD, nlopt::LN_SBPLX, nlopt::GN_DIRECT_L, nlopt::GN_CRS2_LM,
    nlopt::LD_SLSQP,  nlopt::LD_LBFGS,      nlopt::LD_MMA,   nlopt::G_MLSL_LDS};
static_assert(sizeof(kAlgorithms) / sizeof(kAlgorithms[0]) ==
                  static_cast<std::size_t>(NloptAlgorithm::kGMlslLds) + 1,
              "one NLopt algorithm per NloptAlgorithm");

nlopt::algorithm toNlopt(NloptAlgorithm a) { return kAlgorithms[static_cast<std::size_t>(a)]; }

/// NLopt's own name of a result ("XTOL_REACHED").
const char* resultName(nlopt::result r) {
  const char* name = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return name ? name : "UNKNOWN";
}

/// The objective and the exception it threw (NLopt would turn it into its own error).
struct Callback {
  const NloptObjective* objective;
  std::exception_ptr error;
};

double trampoline(const std::vector<double>& x, std::vector<double>& gradient, void* data) {
  auto* c = static_cast<Callback*>(data);
  try {
    return (*c->objective)(x, gradient);
  } catch (...) {
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

NloptOutcome nloptMinimise(const NloptOptions& options, const NloptObjective& objective,
                           std::vector<double>& x) {
  if (options.lower.size() != x.size() || options.upper.size() != x.size())
    throw std::invalid_argument("nloptMinimise: the bounds do not match the variables");
  const auto n = static_cast<unsigned>(x.size());
  nlopt::opt opt(toNlopt(options.algorithm), n);
  opt.set_lower_bounds(options.lower);
  opt.set_upper_bounds(options.upper);
  if (options.max_evaluations > 0) opt.set_maxeval(options.max_evaluations);
  if (options.x_tolerance_abs > 0) opt.set_xtol_abs(options.x_tolerance_abs);
  if (options.x_tolerance_rel > 0) opt.set_xtol_rel(options.x_tolerance_rel);
  if (options.f_tolerance_rel > 0) opt.set_ftol_rel(options.f_tolerance_rel);
  if (!options.initial_step.empty()) opt.set_initial_step(options.initial_step);
  if (options.local) {
    nlopt::opt local(toNlopt(options.local->algorithm), n);
    if (options.local->x_tolerance_rel > 0) local.set_xtol_rel(options.local->x_tolerance_rel);
    if (options.local->max_evaluations > 0) local.set_maxeval(options.local->max_evaluations);
    opt.set_local_optimizer(local);
  }
  if (options.seed) nlopt::srand(*options.seed);
  Callback callback{&objective, nullptr};
  opt.set_min_objective(trampoline, &callback);
  NloptOutcome out;
  try {
    out.result = resultName(opt.optimize(x, out.value));
  } catch (const nlopt::roundoff_limited& e) {
    out.result = "ROUNDOFF_LIMITED";
    out.message = e.what();
  } catch (const nlopt::forced_stop& e) {
    if (callback.error) std::rethrow_exception(callback.error);
    out.result = "FORCED_STOP";
    out.message = e.what();
  } catch (const std::exception& e) {
    if (callback.error) std::rethrow_exception(callback.error);
    out.result = "FAILURE";
    out.message = e.what();
  }
  return out;
}

}  // namespace motomu::identification
