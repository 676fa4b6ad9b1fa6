#pragma once
/// @file slow_parameters.hpp
/// The slow estimator of a two-timescale estimator (docs/two_timescale.md): the slow unknowns
/// theta_s of the shared model (per-tyre slip-stiffness scales k_1, k_2; where asked, the
/// accelerometer offset b, the rear-radius scale rho and the torque scales c_1, c_2) from a
/// long window of past samples, re-solved at a low rate. mu_max is a nuisance inside the window.
///
/// Every `period_s` (at a node sample, synchronously inside update(), on samples <= now) it
/// solves the MHE's window NLP (WindowNlp on MotorcycleMheModel<random walk, 2, E>, all
/// samples or every `stride`-th) over the span (t_a, t] of the current contiguous segment:
///   min  1/2 |x_0 - x̄_0|^2_{P_x^-1} + 1/2 |p - p̄|^2_{P_a^-1}                 broad node prior, arrival cost
///      + sum_k 1/2 w_k sum_i e_ki(x_k, p)^2                                   measurements
///      + sum_k 1/2 |S^-1 (x_{k+1} - F(x_k, p))|^2_{v_x, omega}                 process noise
///      + sum_k 1/2 rho_H(S_mu^-1 (mu_{k+1} - mu_k))                           mu_max increments
///   w_k = exp(tau_k / forgetting_s)   (tau_k <= 0 the middle of interval k less the span's end; w_k = 1 without forgetting)
/// with x_k = [v_x, omega_1, omega_2, mu_max] per node, p = theta_s constant over the window,
/// rho_H the Huber function (threshold mu_huber_delta; 0: quadratic), true bounds on every
/// variable. The arrival cost is a chain without double counting: (p̄, P̄) is the posterior of
/// the latest solve whose span ended at or before max(t - window_s, segment start), t_a its
/// end, P_a = P̄ + diag(q) (t - t_a) (the slow random walk); before any such solve the prior
/// N(nominal, sigma0^2) with t_a the segment start. The span is capped at window_s +
/// period_s. The posterior covariance of p is the p-marginal of the inverse Gauss-Newton
/// Hessian at the solution (sparse Cholesky of the banded Hessian, never a dense inverse).
/// No Ipopt header, no NLP template and no YAML here (pimpl; reader in src/slow_options.cpp).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/estimator_options.hpp"
#include "motomu/mhe/nlp.hpp"

namespace motomu {
class ConfigMap;
}

namespace motomu::mhe {

/// Options of the slow estimator: the shared block (noise, bounds, plausibility, hold, gaps,
/// loads, sub-steps, the slip_stiffness block for k's prior, random walk and bounds, and the
/// error blocks ax_offset, radius_scale, torque_scale; MHE defaults) and its own.
struct SlowParameterOptions : EstimatorOptions {
  double window_s = 20.0;  ///< s, the data span of one solve (the chain step of the arrival cost)
  double period_s = 2.0;   ///< s, between two solves (<= window_s)
  double rate = 10.0;      ///< Hz, node rate inside the window (random walk of mu_max)
  int stride = 1;          ///< every stride-th sample enters the model (1: all)
  double min_window_s = 2.0;  ///< s, the shortest span solved (start, after a gap or a hold)
  /// Huber threshold of the whitened mu_max increment S_mu^-1 (mu_{k+1} - mu_k); 0: quadratic
  /// (the MHE's random walk).
  double mu_huber_delta = 1.0;
  /// > 0: Huber loss on the whitened measurement residuals with this threshold (as the MHE's
  /// huber_delta); 0: least squares.
  double huber_delta = 0.0;
  /// The solver's Hessian weight of a mu_max increment beyond the Huber threshold: the loss's
  /// curvature 0 (true: Newton on the piecewise quadratic) or the IRLS weight delta/|r|
  /// (false). The covariance always uses the IRLS weight (positive definite).
  bool mu_huber_newton = false;
  /// k_i linear in time over the window, k_i(t) = k_i + r_i (t - t_end), with the rates r_i
  /// window parameters too (prior N(0, trend_sigma0^2), bounds +-trend_bound, a random walk
  /// trend_q between windows; the chain's prior moves k by r dt): a drifting tyre (warm-up,
  /// cooling) is estimated at the end of the window instead of at its middle.
  bool stiffness_trend = false;
  double trend_sigma0 = 0.005;  ///< 1/s, prior std of r_i
  double trend_q = 1e-6;        ///< 1/s^3, random walk of r_i (its std grows by sqrt(q t))
  double trend_bound = 0.015;   ///< 1/s, |r_i| <= trend_bound (a true bound)
  /// > 0: s, time constant of the measurements' age weights w = exp(tau / forgetting_s)
  /// (tau <= 0 the age of an interval's middle at the span's end): the window's theta_s is
  /// the recent one's (a warming tyre), at the price of fewer effective samples. 0: every
  /// sample counts alike.
  double forgetting_s = 0.0;
  /// > 0: friction steps as known change points. An interval (t_k, t_k+1] of the window is a
  /// change point where the fast estimate mu_f handed to update() moved by more than this
  /// within the lookback before its end,
  ///   |mu_f(t_k+1) - mu_f(t_k+1 - mu_change_lookback_s)| > mu_change_threshold
  /// and its mu_max increment's std is mu_change_sigma_scale times S_mu: the window takes the
  /// step in mu_max at almost no cost, so the stiffness cannot trade part of it. 0: none.
  double mu_change_threshold = 0.0;
  double mu_change_lookback_s = 0.5;    ///< s, the lookback of mu_change_threshold
  double mu_change_sigma_scale = 30.0;  ///< S_mu's factor at a change point
  double vx_min = 0.1;                  ///< m/s, lower bound of v_x (a true NLP bound)
  IpoptOptions ipopt;  ///< max_iter bounds the cost of a solve (no wall-clock budget)

  SlowParameterOptions();
  /// The numeric keys of the slow estimator's own options with their ranges.
  static const OptionTable<SlowParameterOptions>& table();
  /// Every numeric key (shared, own, "ipopt.*", slip_stiffness.*, the error blocks).
  static std::vector<NumericOption> numericOptions();
  /// The first violated range or cross-field rule, if any (key relative to the options map).
  std::optional<OptionViolation> firstViolation() const;
  /// @throws InputError (key "options.KEY") on a violated range or cross-field rule.
  void validate() const;
  /// Reads a `slow:` mapping (docs/two_timescale.md lists the keys); strict (finish() is
  /// called here). Errors name file, line and key.
  static SlowParameterOptions fromConfig(const ConfigMap& map);

  /// Whether error i of theta's errors (0 b, 1 gamma, 2 rho, 3 c_1, 4 c_2) is estimated.
  bool estimatesError(int i) const { return errorOptions(i).mode == AxOffsetMode::kEstimate; }
  /// Whether the slip stiffness scales are estimated (slip_stiffness.mode).
  bool estimatesStiffness() const { return slip_stiffness.mode == StiffnessMode::kEstimate; }
};

/// The slow estimator's answer: theta_s of the last successful solve with its covariance.
struct SlowParameterEstimate {
  bool available = false;  ///< a solve has succeeded
  double t = 0.0;          ///< s, end of the span of that solve
  double span_s = 0.0;     ///< s, length of its span
  /// The estimated entries (given) with their values; the others nominal, not given.
  SlowParameters parameters;
  /// Std of each entry (0 for those not estimated); before the first solve the prior's.
  double sigma[SlowParameters::kCount] = {0, 0, 0, 0, 0, 0};
  /// Covariance of the entries (row-major, kCount x kCount; zero rows for those not
  /// estimated).
  double covariance[SlowParameters::kCount * SlowParameters::kCount] = {};
  /// s, the time each entry's estimate stands for: a constant theta fitted to a drifting one
  /// is theta(t_c) at the information-weighted time of its data (the window's middle t_w, the
  /// chain prior's time t_p),
  ///   t_c = (I_w t_w + I_a t_p) / (I_w + I_a),   I_a = 1 / P_a,   I_w = 1 / P - 1 / P_a
  /// (diagonal entries; P the posterior, P_a the arrival variance). The solve's t without a
  /// solve.
  double center_t[SlowParameters::kCount] = {0, 0, 0, 0, 0, 0};
  /// Whether rate[j] is known: a solve whose arrival cost came from an earlier solve (the
  /// chain's predecessor, with disjoint data).
  bool rate_given[SlowParameters::kCount] = {false, false, false, false, false, false};
  /// 1/s, the drift of each entry between the predecessor p and this window's own data w,
  ///   r = (theta_w - theta_p) / (t_w - t_c,p),   theta_w = (theta / P - a / P_a) / I_w,
  ///   sigma_r^2 = (1 / I_w + P_p) / (t_w - t_c,p)^2
  /// (theta_w the window's estimate without its prior a, independent of theta_p).
  double rate[SlowParameters::kCount] = {0, 0, 0, 0, 0, 0};
  double rate_sigma[SlowParameters::kCount] = {0, 0, 0, 0, 0, 0};  ///< 1/s, std of rate
  /// With `stiffness_trend`: the in-window rate r_i of k_i (k_i(t') = k_i + r_i (t' - t) over
  /// the span, parameters.value the value at its end t), its std and the covariance of k_i
  /// with r_i, for i = front, rear; trend_given false without the trend or for a pinned k_i.
  bool trend_given[2] = {false, false};
  double trend[2] = {0, 0};             ///< 1/s
  double trend_sigma[2] = {0, 0};       ///< 1/s
  double trend_covariance[2] = {0, 0};  ///< 1/s, cov(k_i, r_i)
};

/// Counters over the life of a slow estimator.
struct SlowStatistics {
  long solves = 0;
  long failures = 0;             ///< solves that did not succeed (estimate kept)
  long covariance_failures = 0;  ///< Hessian not positive definite at the solution (estimate kept)
  long segments = 0;             ///< contiguous segments started (first sample, gaps, holds)
  long iterations = 0;
  double solve_us = 0.0;  ///< sum of the Ipopt solve wall times
  double eval_us = 0.0;   ///< part of solve_us in the NLP evaluations
  double total_us =
      0.0;             ///< sum of the wall times of the solving updates (build, solve, covariance)
  int last_nodes = 0;  ///< nodes of the last solve
  std::string last_status;  ///< solver status text of the last solve
};

/// The slow estimator. Not an Estimator itself (it has no mu_max to report): the two-timescale
/// wrapper (two_timescale.hpp) runs it beside a fast estimator.
class SlowParameterEstimator {
 public:
  /// @throws InputError for invalid options.
  SlowParameterEstimator(const EstimatorModel& model, const SlowParameterOptions& options);
  ~SlowParameterEstimator();
  SlowParameterEstimator(const SlowParameterEstimator&) = delete;
  SlowParameterEstimator& operator=(const SlowParameterEstimator&) = delete;

  /// Takes one sample (causal: it is stored, and a solve uses only samples up to it). Returns
  /// true when a solve ran at this sample (its result, if it succeeded, in latest()).
  bool update(const Sample& sample);
  /// update() with the fast estimator's mu_max at this sample (the change points of
  /// mu_change_threshold; NaN: none known).
  bool update(const Sample& sample, double fast_mu);
  /// The last successful solve's estimate; before the first, the prior (available false).
  const SlowParameterEstimate& latest() const;
  const SlowStatistics& statistics() const;
  const SlowParameterOptions& options() const { return options_; }

  struct Impl;

 private:
  SlowParameterOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motomu::mhe
