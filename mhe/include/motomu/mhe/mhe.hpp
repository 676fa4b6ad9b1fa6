#pragma once
/// @file mhe.hpp
/// The moving-horizon friction estimator `mhe` (docs/mhe.md): a window of the last N MHE
/// intervals (rate option, default 100 Hz) of the 1 kHz samples, states v_x, omega_1, omega_2
/// per node and mu_max (random walk per node, or constant over the window), solved by Ipopt
/// (MUMPS) through the Ipopt-free Nlp interface. Between MHE nodes every update() returns the
/// last estimate propagated by the model (cheap). No Ipopt header, no NLP template and no
/// YAML is included here (pimpl; the reader is mhe/src/mhe_options.cpp).

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/estimator_options.hpp"
#include "motomu/mhe/modes.hpp"
#include "motomu/mhe/nlp.hpp"

namespace motomu {
class ConfigMap;
}

namespace motomu::mhe {

/// Options of the MHE: the shared block (prior, noise, bounds, plausibility, hold, gaps,
/// loads, sub-steps; MHE defaults from mheDefaults()) and the MHE's own.
struct MheOptions : EstimatorOptions {
  int horizon = 20;     ///< N, MHE intervals per full window
  double rate = 100.0;  ///< Hz, MHE node rate (the samples between nodes are all used)
  MuModel mu_model = MuModel::kRandomWalk;
  double vx_min = 0.1;  ///< m/s, lower bound of v_x (a true NLP bound)

  // Arrival cost.
  ArrivalMode arrival = ArrivalMode::kEkf;
  ArrivalMean arrival_mean = ArrivalMean::kFiltered;
  double fixed_mu_sigma = 0.3;     ///< std of the fixed arrival weight (mode fixed, fall-back)
  double fixed_vx_sigma = 0.5;     ///< m/s
  double fixed_omega_sigma = 1.0;  ///< rad/s

  double huber_delta = 0.0;  ///< > 0: Huber measurement cost with this threshold (whitened)
  /// > 0: the downward jump test of mu_max (random-walk mu only) with this threshold h on the
  /// window's generalised likelihood ratio. Every jump_period-th solve the window is solved a
  /// second time without the arrival cost's information about mu_max, from mu_max =
  /// kJumpStartRatio mu_hat at every node (from below, where a saturated tyre's cost has a
  /// clear slope), giving J_1 beside the solve's own J_0; when
  ///   J_0 - J_1 > h   and   mu_1 <= kJumpRatio mu_hat
  /// (mu_1 the second solve's last node) the belief about mu_max is replaced by N(mu_1,
  /// mu_sigma0^2) as inform() does. Why: at a mu_hat far above a new road's, the model's tyre
  /// is in its linear range, where the slip hardly depends on mu_max, so the window's own
  /// solve sees no slope towards the new road and mu_hat walks down at the random walk's pace.
  /// 0: off.
  double jump_threshold = 0.0;
  int jump_period = 1;  ///< solves between two jump tests (1: after every solve)
  /// The solver of the jump test's second solve (Ceres: TinySolver with the `ceres:` options,
  /// about a quarter of Ipopt's cost for these small windows; docs/mhe.md).
  NlpBackend jump_solver = NlpBackend::kCeres;
  /// Accumulate the evidence over tests (a CUSUM of the ratios of the successive windows while
  /// each finds a lower road, each ratio weighted by the share of new intervals
  /// min(1, jump_period / horizon), minus kJumpDrift per test) instead of one window's ratio:
  ///   S <- max(0, S + min(1, P/N) (J_0 - J_1) - kJumpDrift),   jump when S > h.
  bool jump_accumulate = false;
  static constexpr double kJumpDrift = 1.0;  ///< per test, twice the ratio's mean under no jump
  static constexpr double kJumpStartRatio = 0.25;  ///< start of the second solve, times mu_hat
  static constexpr double kJumpRatio = 0.8;        ///< the smallest jump the test reports
  HessianMode hessian = HessianMode::kGaussNewton;
  bool warm_start_duals = true;  ///< warm start: primal (false) or primal-dual (true)
  IpoptOptions ipopt;            ///< incl. budget_ms, the per-update wall-clock budget
  /// The window solver: Ipopt (interior point) or Ceres (Levenberg-Marquardt on the same
  /// cost as a sum of squares, the same bounds; docs/mhe.md). Both use ipopt.budget_ms.
  NlpBackend solver = NlpBackend::kIpopt;
  CeresOptions ceres;  ///< of solver ceres (its budget_ms is ignored: ipopt.budget_ms is used)
  // Shared keys with the MHE's reading: max_gap restarts the window; below v_hold (mean
  // measured wheel speed) the window is stopped and mu_max held (status hold) until the bike
  // is faster again (0 = never).

  MheOptions();
  /// The numeric keys of the MHE's own options with their ranges.
  static const OptionTable<MheOptions>& table();
  /// The numeric keys of the nested `ipopt:` map with their ranges.
  static const OptionTable<IpoptOptions>& ipoptTable();
  /// The numeric keys of the nested `ceres:` map with their ranges.
  static const OptionTable<CeresOptions>& ceresTable();
  /// Every numeric key (shared, own, "ipopt.*", "ceres.*") with its range, for tools.
  static std::vector<NumericOption> numericOptions();
  /// The first violated range or cross-field rule, if any (key relative to `options:`).
  std::optional<OptionViolation> firstViolation() const;
  /// @throws InputError (key "options.KEY") on a violated range or cross-field rule.
  void validate() const;
  /// Reads the `options:` mapping (docs/mhe.md lists the keys); strict: the caller's finish()
  /// rejects unknown top-level keys, the nested `ipopt:` map is finished here. Errors name
  /// file, line and key.
  static MheOptions fromConfig(const ConfigMap& map);
};

/// Counters over the life of an estimator (read by tests, benchmarks and docs).
struct MheStatistics {
  long solves = 0;
  long failures = 0;  ///< failed / non-finite solves
  long timeouts = 0;
  long arrival_fallbacks = 0;
  long restarts = 0;    ///< window restarts after a sample gap
  long jump_tests = 0;  ///< second solves of the jump test (MheOptions::jump_threshold)
  long jumps = 0;       ///< downward jumps of mu_max the jump test found
  /// The jump test's statistic now (jump_accumulate: the CUSUM S, else the last Lambda); 0
  /// after a jump and whenever the window (re)starts: a new window has no evidence yet.
  double jump_evidence = 0.0;
  long iterations = 0;
  double solve_us = 0.0;  ///< sum of the Ipopt solve wall times
  double eval_us = 0.0;   ///< part of solve_us in the NLP evaluations (model, AD, Hessian)
};

class MheEstimator : public Estimator {
 public:
  MheEstimator(const EstimatorModel& model, const MheOptions& options);
  ~MheEstimator() override;
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "mhe"; }
  /// The arrival-cost prior of mu_max: mean (clamped to the bounds) and variance replaced; a
  /// running window restarts at the last sample with this prior (the earlier samples belong
  /// to the road before the information); before the first sample it replaces mu0/mu_sigma0.
  void inform(double t, double prior_mean, double prior_sigma) override;
  /// Estimator::setSlowParameters: the given k_1, k_2 (only with the presumed stiffness) and
  /// errors b, rho, c_i (those the options do not estimate) become the model's known values,
  /// in the running window too (its intervals keep the sub-steps and loads they were built
  /// with). False, changing nothing, when a given entry is estimated by this MHE.
  bool setSlowParameters(const SlowParameters& p) override;
  const MheStatistics& statistics() const;
  const MheOptions& options() const { return options_; }

  struct Impl;

 private:
  MheOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motomu::mhe
