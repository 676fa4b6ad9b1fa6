#pragma once
/// @file tuning.hpp
/// Automatic tuning of an estimator's options on the training part of a suite, scored on its
/// held-out part (`motomu tune`, docs/tuning.md). The search is derivative-free (NLopt, linked
/// privately); the objective is computed by the harness from the same case results as the
/// report, so a tuned setting is judged by the metric rules of docs/harness.md.
///
/// Objective of one estimator on a set of cases (every grid excitation, every seed, every
/// scenario of the part), over all friction steps s of all cases:
///
///   J = (1/S) sum_s c_s + w_safety (1/D) sum_{s downward} o_s / L_s
///   c_s = delay_s / L_s if the step converged, 1 otherwise (a failed case: 1 for every step)
///
/// with L_s the length of the step's window (to the next step or the end of the run), S the
/// number of steps, D the number of downward steps (mu_after < mu_before) of the cases that did
/// not fail and o_s their over-estimation time. J is 0 for instant adaption everywhere and 1 when
/// nothing converges; it rewards short delays and a low excitation threshold together.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "motomu/harness/results.hpp"
#include "motomu/harness/suite.hpp"

namespace motomu::harness {

/// The objective's parts on one set of cases.
struct ObjectiveValue {
  double value = 1.0;        ///< J
  double delay_term = 1.0;   ///< (1/S) sum c_s
  double safety_term = 0.0;  ///< (1/D) sum o_s / L_s (0 without downward steps)
  int steps = 0;             ///< S
  int converged = 0;         ///< converged steps
  int downward_steps = 0;    ///< D
  int failed_cases = 0;
};

/// J of estimator `estimator` (index in info.estimator_names) over the results of the grid
/// excitations (the appended reference excitation is not part of the objective).
/// @throws std::invalid_argument when a result's id is outside the cases of `info`.
ObjectiveValue tuningObjective(const RunInfo& info, const std::vector<CaseResult>& results,
                               int estimator, double safety_weight);

/// One searched option: a key of the estimator config's `options:` mapping ("ipopt.tol" for a
/// nested key), searched in [lower, upper], in log space when `log_scale`.
struct TunedParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
  bool log_scale = false;
  bool integer = false;  ///< rounded to the nearest whole number before use
  double initial = 0.0;  ///< the value in the estimator's config (or its default)
};

/// Resolves "KEY" or "KEY=LO:HI" against the numeric options the estimator type registers
/// (their ranges are the ones its config reader validates: one source of truth). Without an
/// explicit range, a log-scale option is searched in [v0 / 10, 10 v0] and a linear one in
/// v0 +- 50 % (or its whole range when finite and v0 = 0), both inside the valid range.
/// `config` is the estimator's whole config (its `options:` value is the start, v0; a
/// wrapper's: its inline inner estimator's, innermostEstimatorConfig, whose type then counts).
/// @throws InputError naming `where` for an unknown key, a non-numeric value, an explicit range
/// outside the valid one or empty, or a key given twice.
std::vector<TunedParameter> resolveParameters(const std::string& type, const YAML::Node& config,
                                              const std::vector<std::string>& specs,
                                              const std::string& where);

/// The estimator config with `values` (one per parameter) written into its `options:` mapping
/// (a wrapper's: into the one of innermostEstimatorConfig).
YAML::Node withParameters(const YAML::Node& config, const std::vector<TunedParameter>& params,
                          const std::vector<double>& values);

/// Derivative-free NLopt algorithms offered by `motomu tune`.
enum class TuningAlgorithm {
  kSubplex,     ///< LN_SBPLX (local, robust to noise-free plateaus; the default)
  kBobyqa,      ///< LN_BOBYQA (local, quadratic models)
  kNelderMead,  ///< LN_NELDERMEAD
  kDirect,      ///< GN_DIRECT_L (global, deterministic)
  kCrs2,        ///< GN_CRS2_LM (global, seeded: deterministic for a fixed seed)
};
/// "sbplx" | "bobyqa" | "neldermead" | "direct" | "crs2"; @throws InputError otherwise.
TuningAlgorithm tuningAlgorithmFromString(const std::string& name);
const char* toString(TuningAlgorithm a);

/// One objective evaluation of the search.
struct TuningEvaluation {
  int index = 0;               ///< 1-based
  std::vector<double> values;  ///< parameter values (not log)
  ObjectiveValue objective;
  double best = 1.0;  ///< best J so far
  double wall_s = 0.0;
};

struct TuningOptions {
  std::string estimator;            ///< display name of the estimator in the suite
  std::vector<std::string> params;  ///< "KEY" or "KEY=LO:HI"
  int evaluations = 60;             ///< objective evaluations of the search (the budget)
  TuningAlgorithm algorithm = TuningAlgorithm::kSubplex;
  double safety_weight = 0.0;  ///< w_safety of the objective
  int jobs = 1;                ///< worker processes per evaluation
  unsigned seed = 1;           ///< NLopt's seed (stochastic algorithms)
  /// Called after every evaluation of the search (progress lines).
  std::function<void(const TuningEvaluation&)> progress;
};

struct TuningResult {
  std::string estimator, type;
  std::vector<TunedParameter> params;
  std::vector<double> tuned;              ///< best values found
  std::vector<TuningEvaluation> history;  ///< every evaluation of the search
  ObjectiveValue train_default, train_tuned, test_default, test_tuned;
  std::string algorithm;
  int budget = 0;      ///< evaluations allowed
  std::string status;  ///< NLopt's result code
  double wall_s = 0.0;
  int train_cases = 0, test_cases = 0;  ///< cases per evaluation
  YAML::Node tuned_config;              ///< the whole estimator config with the tuned values
};

/// Tunes one estimator of `suite`: the search runs on suite.part(kTrain); the default and the
/// tuned values are then scored on both parts. Deterministic for the same inputs (the cases'
/// results do not depend on the number of jobs).
/// @throws InputError for an unknown estimator, bad parameters or a suite without held-out data.
TuningResult tuneEstimator(const Suite& suite, const TuningOptions& options);

/// TUNE.json: {"estimator", "type", "params": {KEY: value}, "evaluations", "algorithm",
/// "status", "objective": {"train": {"default", "tuned"}, "test": {"default", "tuned"}},
/// "details": {...}}.
nlohmann::json tuningReportJson(const TuningResult& r);

/// The tuned config as YAML text with a header comment (command, budget, scores).
std::string tunedConfigYaml(const TuningResult& r, const std::string& command);

}  // namespace motomu::harness
