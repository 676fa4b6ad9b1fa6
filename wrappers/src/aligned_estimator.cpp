/// @file aligned_estimator.cpp
/// AlignedEstimator (rule in aligned_estimator.hpp) and its `type: aligned` reader.
#include "motomu/wrappers/aligned_estimator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "motomu/core/config.hpp"
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void AlignmentOptions::validate() const {
  if (!(wheel_speed_age >= 0.0 && wheel_speed_age <= 1.0)) {
    throw std::invalid_argument("AlignmentOptions: wheel_speed_age must be in [0, 1] s");
  }
  if (!(ax_window >= 0.0 && ax_window <= 0.5)) {
    throw std::invalid_argument("AlignmentOptions: ax_window must be in [0, 0.5] s");
  }
  if (!(torque_break >= 0.0 && torque_break <= 1e5)) {
    throw std::invalid_argument("AlignmentOptions: torque_break must be in [0, 1e5] N m");
  }
  if (!(torque_lag_front >= 0.0 && torque_lag_front <= 2.0) ||
      !(torque_lag_rear >= 0.0 && torque_lag_rear <= 2.0)) {
    throw std::invalid_argument("AlignmentOptions: torque lags must be in [0, 2] s");
  }
  if (!(ax_limit >= 1.0 && ax_limit <= 1e4)) {
    throw std::invalid_argument("AlignmentOptions: ax_limit must be in [1, 1e4] m/s^2");
  }
  vibration.validate();
}

AlignedEstimator::AlignedEstimator(std::unique_ptr<Estimator> inner, AlignmentOptions options)
    : inner_(std::move(inner)), options_(options), canceller_(options.vibration) {
  if (!inner_) throw std::invalid_argument("AlignedEstimator: no inner estimator");
  options_.validate();
  ring_.resize(64);
}

namespace {
/// The wheel torque behind a logged torque with a first-order lag tau (exact inversion of the
/// discrete lag over the interval dt; the logged value when tau = 0 or no previous value).
double unlag(double logged, double previous, double dt, double tau) {
  if (!(tau > 0.0) || !std::isfinite(logged) || !std::isfinite(previous) || !(dt > 0.0)) {
    return logged;
  }
  const double a = -std::expm1(-dt / tau);
  return previous + (logged - previous) / a;
}
}  // namespace

void AlignedEstimator::push(const Sample& logged) {
  Sample s = logged;
  const double dt = logged.t - logged_time_;
  s.T1 = unlag(logged.T1, logged_t1_, dt, options_.torque_lag_front);
  s.T2 = unlag(logged.T2, logged_t2_, dt, options_.torque_lag_rear);
  logged_t1_ = logged.T1;
  logged_t2_ = logged.T2;
  logged_time_ = logged.t;
  if (size_ == ring_.size()) {
    std::vector<Slot> grown(2 * ring_.size());
    for (std::size_t i = 0; i < size_; ++i) grown[i] = slot(i);
    ring_ = std::move(grown);
    head_ = 0;
  }
  ++size_;
  Slot& n = slot(size_ - 1);
  n.raw = s;
  n.omega1 = kNaN;
  n.omega2 = kNaN;
}

void AlignedEstimator::place(double value, double t_arrival, int wheel) {
  const double target = t_arrival - options_.wheel_speed_age;
  // The sample nearest to the time the value describes, among those not yet handed on.
  std::size_t best = size_ - 1;
  double best_distance = std::abs(slot(best).raw.t - target);
  for (std::size_t i = size_ - 1; i-- > next_;) {
    const double d = std::abs(slot(i).raw.t - target);
    if (d >= best_distance) break;  // times increase: the distance only grows from here
    best = i;
    best_distance = d;
  }
  // Nearer to the last sample handed on than to the next one: that sample has gone to the
  // inner estimator already.
  if (best == next_ && started_ && target < 0.5 * (last_handed_t_ + slot(next_).raw.t)) {
    ++stats_.dropped;
    return;
  }
  (wheel == 0 ? slot(best).omega1 : slot(best).omega2) = value;
  if (best != size_ - 1) ++stats_.placed;
}

Sample AlignedEstimator::aligned(std::size_t i) {
  Slot& c = slot(i);
  Sample out = c.raw;
  out.omega1 = c.omega1;
  out.omega2 = c.omega2;
  if (options_.ax_window > 0.0) {
    const double half = 0.5 * options_.ax_window, t = c.raw.t, tb = options_.torque_break;
    const auto plausible = [&](double ax) { return std::abs(ax) <= options_.ax_limit; };
    // A torque step between buffered samples a and a + 1 (a NaN torque counts as one).
    const auto step = [&](std::size_t a) {
      if (tb <= 0.0) return false;
      const Sample& x = slot(a).raw;
      const Sample& y = slot(a + 1).raw;
      return !(std::abs(y.T1 - x.T1) <= tb) || !(std::abs(y.T2 - x.T2) <= tb);
    };
    double sum = 0.0;
    int n = 0;
    if (plausible(c.raw.ax)) {
      sum = c.raw.ax;
      n = 1;
    }
    // Grown symmetrically, one sample on each side at a time, until the window is full or a
    // torque step lies on either side.
    for (std::size_t d = 1; d <= i && i + d < size_; ++d) {
      const Sample& lo = slot(i - d).raw;
      const Sample& hi = slot(i + d).raw;
      if (lo.t < t - half - 1e-12 || hi.t > t + half + 1e-12) break;
      if (step(i - d) || step(i + d - 1)) break;
      for (const double ax : {lo.ax, hi.ax}) {
        if (plausible(ax)) {
          sum += ax;
          ++n;
        }
      }
    }
    // A missing or implausible a_x is handed on as logged: the inner estimator reports it.
    if (n > 0 && plausible(c.raw.ax)) out.ax = sum / n;
  }
  if (options_.vibration.enabled()) {
    const double tb = options_.torque_break;
    const bool step =
        tb > 0.0 && std::isfinite(handed_t1_) &&
        (!(std::abs(c.raw.T1 - handed_t1_) <= tb) || !(std::abs(c.raw.T2 - handed_t2_) <= tb));
    out.ax = canceller_.filter(out.t, out.ax, out.omega2, step, options_.ax_limit);
  }
  handed_t1_ = c.raw.T1;
  handed_t2_ = c.raw.T2;
  return out;
}

void AlignedEstimator::popFront() {
  head_ = (head_ + 1) % ring_.size();
  --size_;
  --next_;
}

Estimate AlignedEstimator::update(const Sample& sample) {
  const auto start = std::chrono::steady_clock::now();
  if (!std::isfinite(sample.t) || (started_ && !(sample.t > last_t_))) {
    // Not handed on (the inner estimator has samples after it already): the last answer.
    Estimate e = last_;
    e.t = std::isfinite(sample.t) ? sample.t : last_t_;
    e.status = EstimateStatus::kMissing;
    e.detail = std::isfinite(sample.t) ? "sample time not increasing: ignored"
                                       : "sample time not finite: ignored";
    e.update_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return e;
  }
  // After a gap longer than the lag no value can still arrive for the samples before it:
  // everything goes on at once (a frame describing the new sample is then dropped).
  const bool gap = started_ && sample.t - last_t_ > options_.lag();
  push(sample);
  last_t_ = sample.t;
  if (std::isfinite(sample.omega1)) place(sample.omega1, sample.t, 0);
  if (std::isfinite(sample.omega2)) place(sample.omega2, sample.t, 1);
  if (!started_) {
    // Sample 0 at once: an estimate from the first sample on.
    started_ = true;
    last_ = inner_->update(aligned(0));
    last_handed_t_ = slot(0).raw.t;
    next_ = 1;
  }
  const double due = gap ? sample.t : sample.t - options_.lag() + 1e-9;
  while (next_ < size_ && slot(next_).raw.t <= due) {
    last_ = inner_->update(aligned(next_));
    last_handed_t_ = slot(next_).raw.t;
    ++next_;
  }
  // Drop what neither the a_x window nor a late wheel speed can need any more.
  const double keep_from =
      (next_ < size_ ? slot(next_).raw.t : sample.t) - 0.5 * options_.ax_window - 1e-9;
  while (next_ > 0 && slot(0).raw.t < keep_from) popFront();
  Estimate e = last_;
  e.t = sample.t;
  e.update_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return e;
}

void AlignedEstimator::inform(double t, double prior_mean, double prior_sigma) {
  checkPrior(t, prior_mean, prior_sigma);
  inner_->inform(t, prior_mean, prior_sigma);
  last_.mu_max = prior_mean;
  last_.mu_sigma = prior_sigma;
}

namespace {

std::unique_ptr<Estimator> buildAligned(const ConfigMap& config, const EstimatorRegistry& registry,
                                        const BuildContext& context) {
  config.string("type");
  config.string("name", "aligned");
  config.string("description", "");
  const ConfigMap inner_config = innerEstimatorConfig(config);
  if (inner_config.has("type") && inner_config.string("type") == "aligned") {
    config.fail("inner", "the inner estimator of an aligned estimator cannot be aligned itself");
  }
  std::unique_ptr<Estimator> inner = registry.build(inner_config, context);
  const ConfigMap a = config.map("alignment");
  AlignmentOptions o;
  o.wheel_speed_age = a.number("wheel_speed_age", o.wheel_speed_age, 0.0, 1.0);
  o.ax_window = a.number("ax_window", o.ax_window, 0.0, 0.5);
  o.torque_break = a.number("torque_break", o.torque_break, 0.0, 1e5);
  if (a.has("torque_lag")) {
    const ConfigMap lag = a.map("torque_lag");
    o.torque_lag_front = lag.number("T1", o.torque_lag_front, 0.0, 2.0);
    o.torque_lag_rear = lag.number("T2", o.torque_lag_rear, 0.0, 2.0);
    lag.finish();
  } else {
    a.allow("torque_lag");
  }
  o.ax_limit = a.number("ax_limit", o.ax_limit, 1.0, 1e4);
  if (a.has("vibration")) {
    const ConfigMap v = a.map("vibration");
    VibrationOptions& vo = o.vibration;
    vo.orders = v.numberList("orders");
    if (vo.orders.empty() || vo.orders.size() > VibrationOptions::kMaxOrders) {
      v.fail("orders",
             "expected a list of 1 to 4 engine orders (multiples of the crank frequency)");
    }
    for (std::size_t i = 0; i < vo.orders.size(); ++i) {
      if (!(vo.orders[i] > 0.0 && vo.orders[i] <= 20.0)) {
        v.fail("orders[" + std::to_string(i) + "]", "expected an engine order in (0, 20]");
      }
    }
    // `auto` (default) or a number.
    if (v.string("engine_ratio", "auto") != "auto") {
      vo.engine_ratio = v.number("engine_ratio", 0.0, 1e-3, 50.0);
    }
    vo.ratio_min = v.number("ratio_min", vo.ratio_min, 0.1, 49.0);
    vo.ratio_max = v.number("ratio_max", vo.ratio_max, 0.2, 50.0);
    if (!(vo.ratio_max > vo.ratio_min)) v.fail("ratio_max", "expected more than ratio_min");
    vo.search_window = v.number("search_window", vo.search_window, 0.1, 10.0);
    vo.detection = v.number("detection", vo.detection, 2.0, 1e6);
    vo.time_constant = v.number("time_constant", vo.time_constant, 0.01, 10.0);
    vo.min_frequency = v.number("min_frequency", vo.min_frequency, 1.0, 500.0);
    vo.max_speed_age = v.number("max_speed_age", vo.max_speed_age, 1e-3, 1.0);
    v.finish();
  } else {
    a.allow("vibration");
  }
  a.finish();
  config.finish();
  return std::make_unique<AlignedEstimator>(std::move(inner), o);
}

}  // namespace

void registerAlignedEstimator(EstimatorRegistry& registry) {
  registry.addComposite(
      "aligned",
      [](const ConfigMap& config, const EstimatorRegistry& r, const BuildContext& context) {
        return buildAligned(config, r, context);
      },
      // An aligned estimator costs and runs as its inner one.
      [](const ConfigMap& config, const EstimatorRegistry& r) {
        return r.traits(innerEstimatorConfig(config));
      });
}

}  // namespace motomu
