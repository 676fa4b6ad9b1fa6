#pragma once
/// @file nlopt_adapter.hpp
/// The one adapter to NLopt (linked PRIVATE: this header does not include it), used by the
/// least-squares solvers here and by the harness's tuner:
///
///   minimise_x  f(x)   subject to  lower <= x <= upper
///
/// with one of NLopt's algorithms, its stopping rules and its random seed set from plain
/// options, the objective a std::function.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace motomu::identification {

/// The NLopt algorithms motomu uses (NLopt's names: LN local derivative-free, LD local with
/// gradient, GN global derivative-free, G global with a local optimiser).
enum class NloptAlgorithm {
  kLnBobyqa,      ///< LN_BOBYQA
  kLnNelderMead,  ///< LN_NELDERMEAD
  kLnSbplx,       ///< LN_SBPLX (Subplex)
  kGnDirectL,     ///< GN_DIRECT_L
  kGnCrs2Lm,      ///< GN_CRS2_LM (controlled random search)
  kLdSlsqp,       ///< LD_SLSQP
  kLdLbfgs,       ///< LD_LBFGS
  kLdMma,         ///< LD_MMA
  kGMlslLds,      ///< G_MLSL_LDS (multi-start from low-discrepancy points, needs `local`)
};

/// The local optimiser of a multi-start algorithm (G_MLSL_LDS).
struct NloptLocalOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kLdLbfgs;
  double x_tolerance_rel = 0.0;  ///< NLopt's xtol_rel; 0: unused
  int max_evaluations = 0;       ///< NLopt's maxeval; 0: no limit
};

/// The problem's bounds, the algorithm and its stopping rules; a rule at 0 is not used.
struct NloptOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kLnSbplx;
  std::vector<double> lower, upper;        ///< bounds, one per variable (the variables' count)
  int max_evaluations = 0;                 ///< NLopt's maxeval; 0: no limit
  double x_tolerance_abs = 0.0;            ///< NLopt's xtol_abs (every variable); 0: unused
  double x_tolerance_rel = 0.0;            ///< NLopt's xtol_rel; 0: unused
  double f_tolerance_rel = 0.0;            ///< NLopt's ftol_rel; 0: unused
  std::vector<double> initial_step;        ///< the local methods' first step; empty: NLopt's own
  std::optional<unsigned> seed;            ///< nlopt::srand(seed) before the run; none: as it is
  std::optional<NloptLocalOptions> local;  ///< the local optimiser of G_MLSL_LDS
};

/// f(x); fills `gradient` (df/dx, the size of x) when it is not empty (the LD and G algorithms).
using NloptObjective =
    std::function<double(const std::vector<double>& x, std::vector<double>& gradient)>;

/// How a run ended.
struct NloptOutcome {
  /// NLopt's result name: SUCCESS, STOPVAL_REACHED, FTOL_REACHED, XTOL_REACHED,
  /// MAXEVAL_REACHED, MAXTIME_REACHED when it returned; ROUNDOFF_LIMITED, FORCED_STOP or
  /// FAILURE (every other error, invalid arguments included) when it threw.
  std::string result;
  std::string message;  ///< NLopt's error message when it threw; empty when it returned
  double value = 0.0;   ///< f at the returned x (when it returned)
};

/// Runs NLopt from x (updated in place to NLopt's last point) on the objective. An exception
/// the objective throws stops the run and is rethrown here as it was.
/// @throws std::invalid_argument when the bounds' sizes differ from x's.
NloptOutcome nloptMinimise(const NloptOptions& options, const NloptObjective& objective,
                           std::vector<double>& x);

}  // namespace motomu::identification
