#pragma once
/// @file compare.hpp
/// Several estimators over one recorded log (`motomu compare`, Python `motomu.compare`): each
/// replayed in a worker process (runTasks), the estimates side by side per sample and, when
/// the log has truth columns, the harness's metrics per friction step (computeRunMetrics).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motomu/harness/metrics.hpp"
#include "motomu/harness/replay.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/log/log.hpp"

namespace motomu::harness {

/// One estimator's replay of the log.
struct ComparedEstimator {
  std::string name;                      ///< LoadedEstimator::name
  std::string column;                    ///< the CSV suffix: mu_hat_<column>, mu_sigma_<column>
  std::string type;                      ///< the registry type
  std::string config_path;               ///< the config it was built from
  bool real_time = true;                 ///< EstimatorTraits::real_time
  std::vector<double> mu_hat, mu_sigma;  ///< per sample of the log
  std::map<std::string, long> statuses;  ///< EstimateStatus word -> samples
  LogHistogram update_us;                ///< update wall times, microseconds
  /// The metrics against the log's truth mu_max (set iff the log has truth columns).
  std::optional<RunMetrics> metrics;
};

/// The comparison: the log's context channels and every estimator's estimates.
struct Comparison {
  std::vector<double> t, T1, T2, ax;  ///< the log's samples (s, N m, N m, m/s^2)
  /// Utilisation |a_x| / g per sample (g = kStandardGravity); NaN where a_x is missing.
  std::vector<double> utilisation;
  /// The log's truth mu_max per sample; empty when the log has no truth columns.
  std::vector<double> mu_true;
  /// The road-condition class per sample (0 dry .. 3 ponding): the class of the last report
  /// at or before the sample, -1 before the first; empty when the log has no condition
  /// columns.
  std::vector<int> wet_class;
  /// Friction steps scored: the samples where the truth mu_max changes (stepTimesFromTruth).
  std::vector<double> step_times;
  MetricOptions metric_options;
  std::vector<ComparedEstimator> estimators;  ///< in the order given
  bool hasTruth() const { return !mu_true.empty(); }
};

/// g of the utilisation |a_x| / g, m/s^2.
inline constexpr double kStandardGravity = 9.81;

/// Replays `log` through every estimator (in `jobs` forked worker processes, each estimator
/// one task ordered by its relative cost; 0: in this process) and scores the estimates with
/// `metric_options` when the log has truth columns. The estimators are used (updated) only
/// inside the workers; with jobs > 0 the caller's objects stay as built.
/// `cancelled` as in runTasks (asked by the parent while workers compute; with jobs = 0
/// between two samples of a replay every kCancelPollMs).
/// @throws InputError naming the config (key `name`) when two estimators share a column
///   name; std::runtime_error naming the estimator when one fails on the log; RunCancelled
///   when `cancelled` returned true (every worker gone).
Comparison compareEstimators(const MeasurementLog& log, std::vector<LoadedEstimator>& estimators,
                             int jobs, const MetricOptions& metric_options = {},
                             const CancelFunction& cancelled = {});

/// The column suffix of an estimator name: every character outside [A-Za-z0-9_.+-] becomes
/// '_' (a name "ekf, tuned" gives "ekf__tuned").
std::string compareColumnName(const std::string& name);

/// The per-sample CSV: t,T1,T2,ax,utilisation[,wet_class][,mu_max] then
/// mu_hat_<column>,mu_sigma_<column> per estimator (%.17g; mu_max is the log's truth, never
/// an estimate).
std::string comparisonSamplesCsv(const Comparison& c);
/// Per estimator and evaluation window (window 0 = before the first step):
/// estimator,window,t_start,mu_before,mu_after,converged,delay_s,first_entry_s,
/// overestimate_s,samples (empty field = none). Header only without truth.
std::string comparisonWindowsCsv(const Comparison& c);
/// Per estimator: estimator,type,steps,converged_steps,median_delay_s,max_delay_s,
/// overestimate_s (sum over the steps),rmse,max_abs_error,update_us_mean,update_us_p99 and the
/// status counts (ok,gated,hold,missing,failed,timeout). Metric fields empty without truth.
std::string comparisonSummaryCsv(const Comparison& c);
/// Markdown: the summary table, then (with truth) the per-step table.
std::string comparisonMarkdown(const Comparison& c, const std::string& log_name);

/// Renders the comparison figure `figure` from the samples CSV `csv` with
/// scripts/plot_compare.gp in `format` (png | svg | pdf; gnuplot's output appended to
/// `gnuplot_log`). Returns an empty string or a warning (gnuplot missing or failing).
/// @throws InputError for another format (figureExtension).
std::string plotComparison(const Comparison& c, const std::string& csv, const std::string& figure,
                           const std::string& gnuplot_log, const std::string& format = "png");

}  // namespace motomu::harness
