/// @file vibration_canceller.cpp
/// VibrationCanceller (rule in vibration_canceller.hpp).
#include "motomu/wrappers/vibration_canceller.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "motomu/core/covariance.hpp"

namespace motomu {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Prior variance of a parameter that is unknown (RLS start, the level after a torque step).
constexpr double kUnknown = 1e4;
/// Samples a ratio search holds at most (a longer window at a high sample rate is cut).
constexpr std::size_t kSearchCapacity = 1u << 14;
/// Crank cycles of the highest order at ratio_min a search needs at least.
constexpr double kMinSearchCycles = 20.0;
/// Candidate-sample products of the search per sample: the search is spread over the updates
/// (about 50 us each; the first search of four orders over a second takes about 0.2 s).
constexpr long kSearchBudget = 20000;
/// A found ratio is given up (and searched again) when the explained vibration power stays
/// below kLostFraction of its peak over kReferenceMemory s for kLostWindows search windows.
constexpr double kLostFraction = 0.05;
constexpr double kReferenceMemory = 10.0;
constexpr double kLostWindows = 2.0;
/// A failed search is retried after 5 windows, then after twice as many each time, at most this.
constexpr double kMaxRetryWindows = 80.0;
/// The refinement uses this many search windows of data.
constexpr double kRefineWindows = 4.0;
}  // namespace

void VibrationOptions::validate() const {
  if (orders.size() > static_cast<std::size_t>(kMaxOrders)) {
    throw std::invalid_argument("VibrationOptions: at most 4 engine orders");
  }
  for (const double o : orders) {
    if (!(o > 0.0 && o <= 20.0)) {
      throw std::invalid_argument("VibrationOptions: an engine order must be in (0, 20]");
    }
  }
  if (!(engine_ratio >= 0.0 && engine_ratio <= 50.0)) {
    throw std::invalid_argument("VibrationOptions: engine_ratio must be in [0, 50]");
  }
  if (!(ratio_min > 0.0 && ratio_min < 50.0 && ratio_max > ratio_min && ratio_max <= 50.0)) {
    throw std::invalid_argument(
        "VibrationOptions: the ratio search needs 0 < ratio_min < ratio_max <= 50");
  }
  if (!(search_window >= 0.1 && search_window <= 10.0)) {
    throw std::invalid_argument("VibrationOptions: search_window must be in [0.1, 10] s");
  }
  if (!(detection >= 2.0 && detection <= 1e6)) {
    throw std::invalid_argument("VibrationOptions: detection must be in [2, 1e6]");
  }
  if (!(time_constant >= 0.01 && time_constant <= 10.0)) {
    throw std::invalid_argument("VibrationOptions: time_constant must be in [0.01, 10] s");
  }
  if (!(min_frequency >= 1.0 && min_frequency <= 500.0)) {
    throw std::invalid_argument("VibrationOptions: min_frequency must be in [1, 500] Hz");
  }
  if (!(max_speed_age > 0.0 && max_speed_age <= 1.0)) {
    throw std::invalid_argument("VibrationOptions: max_speed_age must be in (0, 1] s");
  }
}

VibrationCanceller::VibrationCanceller(VibrationOptions options) : options_(std::move(options)) {
  options_.validate();
  n_ = 1 + 2 * static_cast<int>(options_.orders.size());
  theta_.setZero(n_);
  p_.setZero(n_, n_);
  phi_.setZero(n_);
  k_.setZero(n_);
  ratio_ = options_.engine_ratio;
  previous_ax_ = kNaN;
  if (options_.enabled() && ratio_ == 0.0) {
    search_ = SearchStage::kSearching;
    search_x_.reserve(kSearchCapacity);
    search_angle_.reserve(kSearchCapacity);
  }
  restart();
}

void VibrationCanceller::restart() {
  reference_ = 0.0;
  lost_time_ = 0.0;
  fit_time_ = 0.0;
  theta_.setZero();
  p_.setZero();
  p_.diagonal().setConstant(kUnknown);
  active_ = false;
}

double VibrationCanceller::lowestOrder() const {
  double lowest = options_.orders.empty() ? 1.0 : options_.orders[0];
  for (const double o : options_.orders) lowest = std::min(lowest, o);
  return lowest;
}

double VibrationCanceller::amplitude(int j) const {
  if (!active_ || j < 0 || 2 * j + 2 >= n_ + 1) return 0.0;
  return std::hypot(theta_(1 + 2 * j), theta_(2 + 2 * j));
}

double VibrationCanceller::highestOrder() const {
  double highest = 0.0;
  for (const double o : options_.orders) highest = std::max(highest, o);
  return highest;
}

void VibrationCanceller::startSearch(double lo, double hi, bool require_detection) {
  job_ = SearchJob{};
  const std::size_t n = search_x_.size();
  const double span = n > 0 ? search_angle_[n - 1] - search_angle_[0] : 0.0;
  job_.running = true;
  job_.detect = require_detection;
  job_.samples = n;
  if (n < 16 || !(span > 0.0) || !(hi > lo)) {
    job_.candidates = 0;  // nothing to search: finishes with 0 at the next advance
    return;
  }
  job_.lo = lo;
  job_.step = 0.25 * 2.0 * kPi / (highestOrder() * span);
  job_.candidates = static_cast<std::size_t>((hi - lo) / job_.step) + 1;
  power_.assign(job_.candidates, 0.0);
  sum_.assign(job_.candidates, std::complex<double>(0.0, 0.0));
}

std::optional<double> VibrationCanceller::advanceSearch() {
  if (job_.candidates == 0) {
    job_.running = false;
    return 0.0;
  }
  const std::size_t n = job_.samples;
  long budget = kSearchBudget;
  while (budget > 0) {
    // P(r_k) accumulated sample by sample: exp(-i o r_k theta_m) = exp(-i o r_0 theta_m) exp(-i o step theta_m)^k.
    const double o = options_.orders[job_.order];
    const std::size_t m = job_.sample;
    const double w =
        0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(m) / static_cast<double>(n - 1));
    const double angle = search_angle_[m] - search_angle_[0];
    // (std::polar needs a magnitude >= 0: the signed weight multiplies a unit phasor.)
    std::complex<double> z = (w * search_x_[m]) * std::polar(1.0, -o * job_.lo * angle);
    const std::complex<double> rotation = std::polar(1.0, -o * job_.step * angle);
    for (std::size_t k = 0; k < job_.candidates; ++k) {
      sum_[k] += z;
      z *= rotation;
    }
    budget -= static_cast<long>(job_.candidates);
    if (++job_.sample < n) continue;
    for (std::size_t k = 0; k < job_.candidates; ++k) power_[k] += std::norm(sum_[k]);
    std::fill(sum_.begin(), sum_.end(), std::complex<double>(0.0, 0.0));
    job_.sample = 0;
    if (++job_.order < options_.orders.size()) continue;
    job_.running = false;
    return peakOfPower();
  }
  return std::nullopt;
}

double VibrationCanceller::peakOfPower() {
  const std::size_t candidates = job_.candidates;
  const auto peak =
      static_cast<std::size_t>(std::max_element(power_.begin(), power_.end()) - power_.begin());
  if (!(power_[peak] > 0.0)) return 0.0;
  if (job_.detect) {
    sorted_ = power_;
    std::nth_element(sorted_.begin(), sorted_.begin() + static_cast<long>(candidates / 2),
                     sorted_.end());
    if (!(power_[peak] >= options_.detection * sorted_[candidates / 2])) return 0.0;
  }
  double offset = 0.0;
  if (peak > 0 && peak + 1 < candidates) {
    const double a = power_[peak - 1], b = power_[peak], c = power_[peak + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature < 0.0) offset = std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
  }
  return job_.lo + (static_cast<double>(peak) + offset) * job_.step;
}

void VibrationCanceller::clearSearch() {
  search_x_.clear();
  search_angle_.clear();
  previous_ax_ = kNaN;
  job_.running = false;
}

void VibrationCanceller::finishSearch(double t, double found) {
  if (search_ == SearchStage::kSearching) {
    if (found == 0.0) {
      clearSearch();
      // Retried after 5, 10, 20 ... 80 windows: a bike without vibration pays a search rarely.
      search_after_ = t + retry_windows_ * options_.search_window;
      retry_windows_ = std::min(2.0 * retry_windows_, kMaxRetryWindows);
      return;
    }
    ratio_ = found;
    coarse_step_ = job_.step;
    search_ = SearchStage::kRefining;  // the buffer goes on filling for the refinement
    return;
  }
  if (found > 0.0) ratio_ = found;
  search_ = SearchStage::kDone;
  clearSearch();
  restart();  // the crank phase of the new ratio: the amplitudes are learnt again
}

void VibrationCanceller::collect(double t, double ax, bool level_step, double ax_limit) {
  const bool usable = std::isfinite(ax) && std::abs(ax) <= ax_limit;
  if (usable && std::isfinite(previous_ax_) && !level_step && search_x_.size() < kSearchCapacity) {
    if (search_x_.empty()) search_start_ = t;
    search_x_.push_back(ax - previous_ax_);
    search_angle_.push_back(wheel_angle_);
  }
  previous_ax_ = usable ? ax : kNaN;
  if (!job_.running) {
    if (search_x_.empty()) return;
    const double span = search_angle_.back() - search_angle_.front();
    // Enough crank cycles for the highest order at the lowest ratio, or a full buffer.
    const bool full = search_x_.size() >= kSearchCapacity;
    const bool cycles = span * options_.ratio_min * highestOrder() >= 2.0 * kPi * kMinSearchCycles;
    if (search_ == SearchStage::kSearching) {
      if ((t - search_start_ < options_.search_window || !cycles) && !full) return;
      startSearch(options_.ratio_min, options_.ratio_max, true);
    } else {
      // kRefining: the ratio again from kRefineWindows x the data, around the coarse value.
      if (t - search_start_ < kRefineWindows * options_.search_window && !full) return;
      startSearch(std::max(options_.ratio_min, ratio_ - 2.0 * coarse_step_),
                  std::min(options_.ratio_max, ratio_ + 2.0 * coarse_step_), false);
    }
  }
  if (const std::optional<double> found = advanceSearch()) finishSearch(t, *found);
}

double VibrationCanceller::filter(double t, double ax, double omega2, bool level_step,
                                  double ax_limit) {
  if (!options_.enabled() || !std::isfinite(t) || (started_ && !(t > last_t_))) return ax;
  const double dt = started_ ? t - last_t_ : 0.0;
  started_ = true;
  last_t_ = t;
  if (std::isfinite(omega2)) {
    if (t - omega2_time_ <= options_.max_speed_age) {
      // Between two wheel-speed values the speed is taken as linear (trapezoid rule).
      wheel_angle_base_ += 0.5 * (omega2_ + omega2) * (t - omega2_time_);
    } else {
      // After a gap the crank phase is lost: the fit (and a search) start again.
      wheel_angle_base_ = wheel_angle_;
      if (active_) restart();
      clearSearch();
    }
    omega2_ = omega2;
    omega2_time_ = t;
  }
  const bool speed_known = t - omega2_time_ <= options_.max_speed_age;
  // Beyond the last value, extrapolated with it.
  if (speed_known) wheel_angle_ = wheel_angle_base_ + omega2_ * (t - omega2_time_);
  const double wheel_hz = std::abs(omega2_) / (2.0 * kPi);
  const double ratio_for_check = ratio_ > 0.0 ? ratio_ : options_.ratio_min;
  if (!speed_known || !(lowestOrder() * ratio_for_check * wheel_hz >= options_.min_frequency)) {
    if (active_) restart();
    clearSearch();
    return ax;
  }
  if (search_ != SearchStage::kDone && t >= search_after_) collect(t, ax, level_step, ax_limit);
  if (ratio_ == 0.0) return ax;
  if (!active_) {
    restart();
    active_ = true;
  }
  const double psi = ratio_ * wheel_angle_;
  phi_(0) = 1.0;
  for (std::size_t j = 0; j < options_.orders.size(); ++j) {
    const double angle = options_.orders[j] * psi;
    phi_(1 + 2 * j) = std::cos(angle);
    phi_(2 + 2 * j) = std::sin(angle);
  }
  // The a priori vibration of this sample.
  const double vibration = phi_.tail(n_ - 1).dot(theta_.tail(n_ - 1));
  if (!std::isfinite(ax) || !(std::abs(ax) <= ax_limit)) return ax;
  if (level_step) {
    // A new level, unknown and uncorrelated with the amplitudes.
    p_.row(0).setZero();
    p_.col(0).setZero();
    p_(0, 0) = kUnknown;
  }
  // RLS with forgetting lambda: k = P phi / (lambda + phi' P phi), theta += k e, P = (P - k phi' P) / lambda.
  const double lambda = std::exp(-dt / options_.time_constant);
  k_.noalias() = p_ * phi_;
  k_ /= lambda + phi_.dot(k_);
  theta_ += k_ * (ax - phi_.dot(theta_));
  p_ -= k_ * (p_ * phi_).transpose();
  symmetrize(p_);
  // The regressor [1, cos, sin, ...] keeps exciting every parameter while the crank turns, so
  // P stays bounded under the forgetting.
  p_ /= lambda;
  if (options_.engine_ratio == 0.0 && search_ == SearchStage::kDone) watchForAnotherGear(dt);
  return ax - vibration;
}

void VibrationCanceller::watchForAnotherGear(double dt) {
  // The explained vibration power against its recent peak (memory kReferenceMemory): in
  // another gear the orders of the kept ratio are incoherent and the amplitudes fall to the
  // noise's (about 1 % of a 0.3 m/s^2 order).
  // Not while the fit is young: its first amplitudes (few samples) can be far off.
  fit_time_ += dt;
  if (fit_time_ < 3.0 * options_.time_constant) return;
  const double explained = theta_.tail(n_ - 1).squaredNorm();
  reference_ = std::max(explained, reference_ * std::exp(-dt / kReferenceMemory));
  lost_time_ = explained < kLostFraction * reference_ ? lost_time_ + dt : 0.0;
  if (!(lost_time_ > kLostWindows * options_.search_window)) return;
  // The ratio is searched again (a gear change, or the engine stopped).
  ratio_ = 0.0;
  search_ = SearchStage::kSearching;
  retry_windows_ = 5.0;
  search_after_ = -1e300;
  clearSearch();
  restart();
}

}  // namespace motomu
