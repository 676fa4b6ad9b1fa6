/// @file metrics.cpp
/// Metric rules of ARCHITECTURE.md; see docs/harness.md for the exact definitions.
#include "motomu/harness/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motomu::harness {

void MetricOptions::validate() const {
  if (!(band > 0.0 && band < 1.0)) throw std::invalid_argument("band must be in (0, 1)");
  if (!(rmse_skip_s >= 0.0) || !std::isfinite(rmse_skip_s)) {
    throw std::invalid_argument("rmse_skip_s must be >= 0");
  }
}

double RunMetrics::convergedFraction() const {
  return steps == 0 ? 1.0 : static_cast<double>(converged_steps) / steps;
}

namespace {
constexpr double kTimeTol = 1e-9;  ///< s

/// |mu_hat - mu_true| <= band * mu_true; false for NaN.
bool inBand(double mu_true, double mu_hat, double band) {
  return std::abs(mu_hat - mu_true) <= band * mu_true;
}

/// mu_hat > (1 + band) mu_true; false for NaN.
bool overEstimates(double mu_true, double mu_hat, double band) {
  return mu_hat > (1.0 + band) * mu_true;
}

/// The time sample i stands for: up to the next sample, or (last sample) the spacing before it.
double holdTime(const std::vector<double>& t, std::size_t i) {
  if (i + 1 < t.size()) return t[i + 1] - t[i];
  return i > 0 ? t[i] - t[i - 1] : 0.0;
}
}  // namespace

WindowMetrics windowMetrics(const std::vector<double>& t, const std::vector<double>& mu_true,
                            const std::vector<double>& mu_hat, std::size_t begin, std::size_t end,
                            double t_s, double band) {
  WindowMetrics w;
  w.t_start = t_s;
  w.samples = static_cast<int>(end > begin ? end - begin : 0);
  if (end <= begin) return w;
  w.mu_after = mu_true[begin];
  w.mu_before = begin > 0 ? mu_true[begin - 1] : mu_true[begin];
  for (std::size_t i = begin; i < end; ++i) {
    if (inBand(mu_true[i], mu_hat[i], band)) {
      w.first_entry_s = std::max(0.0, t[i] - t_s);
      break;
    }
  }
  for (std::size_t i = begin; i < end; ++i) {
    if (overEstimates(mu_true[i], mu_hat[i], band)) w.overestimate_s += holdTime(t, i);
  }
  // Walk back from the end of the window while the samples stay in the band.
  std::size_t j = end;
  while (j > begin && inBand(mu_true[j - 1], mu_hat[j - 1], band)) --j;
  if (j < end) {
    w.converged = true;
    w.delay_s = std::max(0.0, t[j] - t_s);
  }
  return w;
}

namespace {
/// The observable steps of a run from t_first to t_last, sorted: t_first < t_s <= t_last (a
/// step at the first sample is the initial condition, one after the last is never seen).
std::vector<double> observableSteps(const std::vector<double>& step_times, double t_first,
                                    double t_last) {
  std::vector<double> steps;
  for (double ts : step_times) {
    if (ts > t_first + kTimeTol && ts <= t_last + kTimeTol) steps.push_back(ts);
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}
}  // namespace

std::vector<bool> scoredWindows(const std::vector<double>& step_times, double t_first,
                                double t_last) {
  const std::vector<double> steps = observableSteps(step_times, t_first, t_last);
  const auto spans = [](double from, double to) { return to - from >= kMinWindowS - kTimeTol; };
  std::vector<bool> out;
  out.reserve(steps.size() + 1);
  out.push_back(spans(t_first, steps.empty() ? t_last : steps.front()));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    out.push_back(spans(steps[k], k + 1 < steps.size() ? steps[k + 1] : t_last));
  }
  return out;
}

RunMetrics computeRunMetrics(const std::vector<double>& t, const std::vector<double>& mu_true,
                             const std::vector<double>& mu_hat,
                             const std::vector<double>& step_times, const MetricOptions& options) {
  options.validate();
  if (mu_true.size() != t.size() || mu_hat.size() != t.size()) {
    throw std::invalid_argument("computeRunMetrics: t, mu_true and mu_hat differ in length");
  }
  RunMetrics run;
  if (t.empty()) return run;
  const double t0 = t.front(), t_last = t.back();
  const std::vector<double> steps = observableSteps(step_times, t0, t_last);
  // Window boundaries as sample indices: first sample with t >= t_s.
  // A sample within kTimeTol of t_s counts as at t_s (sample times are sums of steps).
  auto firstAtOrAfter = [&](double ts) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), ts - kTimeTol) -
                                    t.begin());
  };
  const std::vector<bool> scored = scoredWindows(steps, t0, t_last);
  const std::size_t first_step = steps.empty() ? t.size() : firstAtOrAfter(steps.front());
  if (first_step > 0 && scored[0]) {
    WindowMetrics w = windowMetrics(t, mu_true, mu_hat, 0, first_step, t0, options.band);
    w.index = 0;
    run.windows.push_back(w);
  }
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!scored[k + 1]) continue;  // shorter than kMinWindowS: not scored
    const std::size_t b = firstAtOrAfter(steps[k]);
    const std::size_t e = k + 1 < steps.size() ? firstAtOrAfter(steps[k + 1]) : t.size();
    WindowMetrics w = windowMetrics(t, mu_true, mu_hat, b, e, steps[k], options.band);
    w.index = static_cast<int>(k + 1);
    run.windows.push_back(w);
    ++run.steps;
    if (w.converged) ++run.converged_steps;
  }
  // RMSE and max |error| after the first rmse_skip_s seconds.
  double sum_sq = 0.0, max_abs = 0.0;
  std::size_t n = 0;
  bool finite = true;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 + options.rmse_skip_s) continue;
    const double e = mu_hat[i] - mu_true[i];
    if (!std::isfinite(e)) {
      finite = false;
      break;
    }
    sum_sq += e * e;
    max_abs = std::max(max_abs, std::abs(e));
    ++n;
  }
  if (finite && n > 0) {
    run.rmse = std::sqrt(sum_sq / static_cast<double>(n));
    run.max_abs_error = max_abs;
  }
  return run;
}

std::vector<double> stepTimesFromTruth(const std::vector<double>& t,
                                       const std::vector<double>& mu_true) {
  if (mu_true.size() != t.size()) {
    throw std::invalid_argument("stepTimesFromTruth: t and mu_true differ in length");
  }
  std::vector<double> steps;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (mu_true[i] != mu_true[i - 1]) steps.push_back(t[i]);
  }
  return steps;
}

std::optional<double> excitationThreshold(std::vector<SweepCount> points, double required) {
  std::sort(points.begin(), points.end(),
            [](const SweepCount& a, const SweepCount& b) { return a.excitation < b.excitation; });
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].excitation == points[i - 1].excitation) {
      throw std::invalid_argument("excitationThreshold: duplicate grid value");
    }
  }
  // converged / total >= required, in integers when required is a whole percentage.
  const long percent = std::lround(required * 100.0);
  const bool integral = std::abs(required * 100.0 - static_cast<double>(percent)) < 1e-9;
  auto meets = [&](const SweepCount& p) {
    if (p.total <= 0) return false;
    if (integral) return p.converged * 100 >= percent * p.total;
    return static_cast<double>(p.converged) >= required * static_cast<double>(p.total);
  };
  std::optional<double> threshold;
  for (std::size_t i = points.size(); i-- > 0;) {
    if (!meets(points[i])) break;
    threshold = points[i].excitation;
  }
  return threshold;
}

namespace {
constexpr double kHistBase = 1e-3;
const double kHistLogRatio = std::log(1.01);
}  // namespace

void LogHistogram::add(double value) {
  if (!std::isfinite(value)) return;
  int bin = 0;
  if (value > kHistBase)
    bin = static_cast<int>(std::floor(std::log(value / kHistBase) / kHistLogRatio));
  ++bins_[bin];
  if (count_ == 0) {
    min_ = max_ = value;
  } else {
    min_ = std::min(min_, value);
    max_ = std::max(max_, value);
  }
  ++count_;
  sum_ += value;
}

void LogHistogram::merge(const LogHistogram& other) {
  if (other.count_ == 0) return;
  for (const auto& [bin, n] : other.bins_) bins_[bin] += n;
  if (count_ == 0) {
    min_ = other.min_;
    max_ = other.max_;
  } else {
    min_ = std::min(min_, other.min_);
    max_ = std::max(max_, other.max_);
  }
  count_ += other.count_;
  sum_ += other.sum_;
}

double LogHistogram::quantile(double q) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto rank = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_) - 1e-9)));
  std::int64_t seen = 0;
  for (const auto& [bin, n] : bins_) {
    seen += n;
    if (seen >= rank) {
      const double centre = kHistBase * std::exp((bin + 0.5) * kHistLogRatio);
      return std::clamp(centre, min_, max_);
    }
  }
  return max_;
}

LogHistogram LogHistogram::fromParts(std::map<int, std::int64_t> bins, double min, double max,
                                     double sum) {
  LogHistogram h;
  h.bins_ = std::move(bins);
  for (const auto& [bin, n] : h.bins_) h.count_ += n;
  h.min_ = min;
  h.max_ = max;
  h.sum_ = sum;
  return h;
}

void IntHistogram::merge(const IntHistogram& other) {
  for (const auto& [v, n] : other.bins_) bins_[v] += n;
}

std::int64_t IntHistogram::count() const {
  std::int64_t n = 0;
  for (const auto& [v, c] : bins_) n += c;
  return n;
}

std::optional<int> IntHistogram::median() const {
  const std::int64_t n = count();
  if (n == 0) return std::nullopt;
  const std::int64_t rank = (n + 1) / 2;
  std::int64_t seen = 0;
  for (const auto& [v, c] : bins_) {
    seen += c;
    if (seen >= rank) return v;
  }
  return bins_.rbegin()->first;
}

std::optional<int> IntHistogram::max() const {
  if (bins_.empty()) return std::nullopt;
  return bins_.rbegin()->first;
}

}  // namespace motomu::harness
