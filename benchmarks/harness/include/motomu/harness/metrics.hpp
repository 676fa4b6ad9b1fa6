#pragma once
/// @file metrics.hpp
/// Metrics on estimate traces, exactly as defined in ARCHITECTURE.md ("Metric definitions") and
/// docs/harness.md. Pure functions on plain vectors: no simulation, no estimator, no I/O.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace motomu::harness {

/// Settings of the metric rules.
struct MetricOptions {
  double band = 0.10;      ///< relative convergence band: |mu_hat - mu_max| <= band * mu_max
  double rmse_skip_s = 1;  ///< RMSE and max |error| use samples with t >= t_0 + rmse_skip_s
  void validate() const;   ///< throws std::invalid_argument
};

/// One evaluation window: from a friction step at t_s (or, for the initial window, from the
/// first sample) to the next step or the end of the run.
struct WindowMetrics {
  int index = 0;           ///< 0 = initial window (before the first step), k = k-th step
  double t_start = 0.0;    ///< t_s (initial window: time of the first sample)
  double mu_before = 0.0;  ///< true mu_max at the last sample before t_s (initial: = mu_after)
  double mu_after = 0.0;   ///< true mu_max at the first sample at or after t_s
  bool converged = false;
  std::optional<double> delay_s;        ///< enter-and-stay time minus t_s (set iff converged)
  std::optional<double> first_entry_s;  ///< first time inside the band minus t_s
  int samples = 0;                      ///< samples in the window
  /// Over-estimation time (safety): the time in the window during which
  /// mu_hat > (1 + band) mu_true, each sample held until the next one (see windowMetrics).
  double overestimate_s = 0.0;
  /// Information delay (docs/information.md): the earliest t - t_s with 2 sigma_CRLB(t) <=
  /// band mu_max; nullopt = "none" in the window (or not computed: the initial window).
  /// Set by the runner from the simulated truth, the same for every estimator of a group.
  std::optional<double> info_delay_s;
  /// The same with the tyre unknown (docs/information.md, "The tyre unknown"): the slip
  /// stiffness scales k_1, k_2 unknown constants of the log, learnt from every sample.
  std::optional<double> info_delay_unknown_tyre_s;
  /// True for a friction step to a lower mu_max (mu_after < mu_before): the steps after which
  /// an over-estimate lets a rider or a controller ask for grip that is not there.
  bool downward() const { return index >= 1 && mu_after < mu_before; }
};

/// Calls visit(name, field) for every field of a window, in this order, with the names of a
/// case's JSON (cases/*.jsonl, docs/harness.md) and of the Python window dict: the one field
/// list of the JSON writer, the JSON reader and the Python bindings. W is WindowMetrics (the
/// reader fills the fields) or const WindowMetrics.
template <class W, class Visitor>
std::enable_if_t<std::is_same_v<std::remove_const_t<W>, WindowMetrics>> visitFields(
    W& w, Visitor&& visit) {
  visit("index", w.index);
  visit("t_start", w.t_start);
  visit("mu_before", w.mu_before);
  visit("mu_after", w.mu_after);
  visit("converged", w.converged);
  visit("delay_s", w.delay_s);
  visit("first_entry_s", w.first_entry_s);
  visit("samples", w.samples);
  visit("overestimate_s", w.overestimate_s);
  visit("info_delay_s", w.info_delay_s);
  visit("info_delay_unknown_tyre_s", w.info_delay_unknown_tyre_s);
}

/// Metrics of one run (one estimator on one measurement log).
struct RunMetrics {
  std::vector<WindowMetrics> windows;   ///< initial window first (if it has samples), then steps
  std::optional<double> rmse;           ///< of mu_hat - mu_max after the first second; null if
                                        ///< an estimate there is not finite or no sample is left
  std::optional<double> max_abs_error;  ///< same samples
  int steps = 0;                        ///< friction steps evaluated (initial window excluded)
  int converged_steps = 0;
  /// converged_steps / steps (1 when there is no step: nothing to converge to).
  double convergedFraction() const;
};

/// Calls visit(name, field) for the run's own fields (not its windows, which have their
/// visitFields), with the names of a case's JSON and of the Python metrics dict. R is
/// RunMetrics or const RunMetrics.
template <class R, class Visitor>
std::enable_if_t<std::is_same_v<std::remove_const_t<R>, RunMetrics>> visitFields(R& r,
                                                                                 Visitor&& visit) {
  visit("rmse", r.rmse);
  visit("max_abs_error", r.max_abs_error);
  visit("steps", r.steps);
  visit("converged_steps", r.converged_steps);
}

/// Metrics of one window [begin, end) of the sample arrays (all of the same length).
/// Adaption delay: the earliest sample time t_j >= t_s such that every sample j..end-1 lies in
/// the band, minus t_s; not converged when the last sample of the window is outside (or the
/// window is empty). First entry: the first sample time in the band minus t_s.
/// A sample is in the band iff |mu_hat - mu_true| <= band * mu_true (NaN is never in the band).
/// Over-estimation time: sum over the window's samples j with mu_hat_j > (1 + band) mu_true_j of
/// (t_{j+1} - t_j), where t_{j+1} is the next sample of the run (also past the window's end) and
/// the run's last sample is held for the spacing before it; NaN is never an over-estimate.
WindowMetrics windowMetrics(const std::vector<double>& t, const std::vector<double>& mu_true,
                            const std::vector<double>& mu_hat, std::size_t begin, std::size_t end,
                            double t_s, double band);

/// The shortest window that is scored, s. A window spans T = t_s(k+1) - t_s(k) (the initial
/// window t_s(1) - t_0, the last one t_last - t_s(k): the run's last sample time); one with
/// T < kMinWindowS (1e-9 s tolerance) is dropped: not a window of RunMetrics, not a step of
/// `steps`/`converged_steps`, of a suite's summary or of a comparison. Such a window (e.g. a
/// step at the very end of a run: one sample) says nothing about adaption: 0.5 s is below
/// every adaption delay measured on the quick paper suite (shortest 0.64 s, the MHE), so it
/// could only be "converged" by the previous estimate lying in the new band, or else be scored
/// "not converged" whatever the estimator does. docs/harness.md, "Metric rules".
inline constexpr double kMinWindowS = 0.5;

/// Which windows of a run from t_first to t_last with the friction steps `step_times` are
/// scored: element 0 the initial window, element k (1-based) the window of the k-th
/// observable step (t_first < t_s <= t_last, sorted; WindowMetrics::index), true when its span
/// is at least kMinWindowS. The one rule of computeRunMetrics and of the suite
/// summary (which counts a scenario's steps with t_first = 0, t_last = its duration).
std::vector<bool> scoredWindows(const std::vector<double>& step_times, double t_first,
                                double t_last);

/// All metrics of a run. `step_times` are the instants t_s of the friction steps (ascending);
/// a step at or after the last sample time is not observable and is skipped; a step before or
/// at the first sample is not a step (it is the initial condition). The window of step k is
/// the samples with t_s(k) <= t < t_s(k+1) (the last window runs to the end of the run); a
/// sample time within 1e-9 s of t_s counts as at t_s (delays are clamped at 0). Windows
/// shorter than kMinWindowS are dropped (scoredWindows); the others keep their index k.
RunMetrics computeRunMetrics(const std::vector<double>& t, const std::vector<double>& mu_true,
                             const std::vector<double>& mu_hat,
                             const std::vector<double>& step_times, const MetricOptions& options);

/// The friction steps of a log with a truth column: the times t_i of the samples whose
/// mu_true differs from the sample before (exactly the steps of a simulated log, whose mu_max
/// changes only with lambda_mux). @throws std::invalid_argument for different lengths.
std::vector<double> stepTimesFromTruth(const std::vector<double>& t,
                                       const std::vector<double>& mu_true);

/// Converged steps at one grid value of the excitation sweep (all seeds, all scenarios).
struct SweepCount {
  double excitation = 0.0;
  long converged = 0;
  long total = 0;
};

/// Excitation threshold: the lowest grid value e such that at e and at every higher grid value
/// converged / total >= required (compared exactly in integers for required = k/100). A grid
/// value with total == 0 never meets the requirement. nullopt if even the highest grid value
/// fails. `points` need not be sorted; duplicate excitations are an error
/// (std::invalid_argument).
std::optional<double> excitationThreshold(std::vector<SweepCount> points, double required = 0.95);

/// Log-spaced histogram of positive values (update wall times): bin k holds values in
/// [base * r^k, base * r^(k+1)) with r = 1.01 and base = 1e-3; values <= base go to bin 0.
/// Quantiles are reported as the geometric centre of the bin (within 0.5 % of the true value),
/// clipped to [min, max] (both exact); max and count are exact. Mergeable, serialisable.
class LogHistogram {
 public:
  void add(double value);
  void merge(const LogHistogram& other);
  std::int64_t count() const { return count_; }
  double min() const { return min_; }
  double max() const { return max_; }
  double sum() const { return sum_; }
  /// Nearest-rank quantile: the bin holding the ceil(q * n)-th smallest value. NaN if empty.
  double quantile(double q) const;
  const std::map<int, std::int64_t>& bins() const { return bins_; }
  /// Restores a histogram from its parts (for deserialisation).
  static LogHistogram fromParts(std::map<int, std::int64_t> bins, double min, double max,
                                double sum);

 private:
  std::map<int, std::int64_t> bins_;
  std::int64_t count_ = 0;
  double min_ = 0.0, max_ = 0.0, sum_ = 0.0;
};

/// Exact histogram of small integers (solver iterations).
class IntHistogram {
 public:
  void add(int value) { ++bins_[value]; }
  void merge(const IntHistogram& other);
  std::int64_t count() const;
  /// Nearest-rank median: the ceil(n/2)-th smallest value; nullopt if empty.
  std::optional<int> median() const;
  std::optional<int> max() const;
  std::map<int, std::int64_t>& bins() { return bins_; }
  const std::map<int, std::int64_t>& bins() const { return bins_; }

 private:
  std::map<int, std::int64_t> bins_;
};

}  // namespace motomu::harness
