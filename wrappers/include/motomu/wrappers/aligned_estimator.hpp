#pragma once
/// @file aligned_estimator.hpp
/// Multi-rate, delayed measurements for any estimator (docs/sensors.md, "Aligned
/// measurements"): a wrapper that puts every measurement at the time it describes before the
/// inner estimator sees it. No YAML here: the reader (`type: aligned`) is in
/// aligned_estimator.cpp.
///
/// A wheel-speed value that arrives in the sample at time t_k describes the wheel at
/// t_k - wheel_speed_age (the CAN latency plus half the frame over which the ECU averaged the
/// tooth periods). The inner estimator runs a fixed lag D behind the samples,
///   D = max(wheel_speed_age, ax_window / 2),
/// and gets sample j (time t_j <= t_n - D, torques and time as logged) with
///   omega_i,j = the value that arrived at t_k with |t_k - wheel_speed_age - t_j| smallest (NaN if none),
///   a_x,j = mean of the a_x with |a_x| <= ax_limit of the samples j - d .. j + d, d the largest with |t_(j+-d) - t_j| <= ax_window / 2 and no torque step (torque_break) inside (centred: a ramp passes unchanged, vibration at f averages to about sinc(pi f W); a torque step is not smeared),
/// and each torque with a lag tau_i > 0 (logged y_k = y_(k-1) + a_k (T_k - y_(k-1)), a_k = 1 - exp(-(t_k - t_(k-1))/tau_i)) inverted exactly,
///   T_i,k = y_(k-1) + (y_k - y_(k-1)) / a_k   (y the logged torque; a missing one restarts it),
/// so every channel of an inner sample refers to t_j. With `vibration` the engine orders are
/// then removed from a_x,j (vibration_canceller.hpp; a torque step between inner samples j - 1
/// and j restarts the canceller's level). The answer at t_n is the inner estimate
/// after its newest sample (states of t_n - D; t set to t_n). Sample 0 is passed on at once so
/// that an estimate exists from the first sample on, and after a gap longer than D every
/// buffered sample and the new one at once (the inner estimator reports the gap). A sample
/// with a time that is not finite or not increasing is not handed on: the answer is the last
/// one with status missing.

#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/wrappers/vibration_canceller.hpp"

namespace motomu {

class EstimatorRegistry;

/// Ages and filters of the aligned channels (YAML `alignment:` of a `type: aligned` file).
struct AlignmentOptions {
  /// s, age of a wheel-speed value when it arrives, in [0, 1]: CAN latency + half the frame
  /// period (+ half a sample when the log shows the frame at the first sample after it).
  double wheel_speed_age = 0.0;
  /// s, width of the centred moving average of a_x, in [0, 0.5]; 0 = a_x as logged.
  double ax_window = 0.0;
  /// N m per sample, in [0, 1e5]: a change of T_1 or T_2 between two samples larger than this
  /// is a torque step, and the a_x window of a sample ends before the first step on either
  /// side (staying symmetric): a_x steps with the torque, an average across the step would
  /// smear it over the window. 0: the window never ends early.
  double torque_break = 20.0;
  /// s, in [0, 2]: first-order lag of the logged brake (T1) and drive (T2) torque behind the
  /// wheel's (an engine map's torque model, a filtered pressure signal); 0 = none. The lag is
  /// inverted before the inner estimator sees the torque (see the rule above); the inversion
  /// multiplies the logged torque's sample-to-sample noise by about tau / dt (30 at 30 ms and
  /// 1 kHz), so it suits a smooth signal such as an engine map's output.
  double torque_lag_front = 0.0;
  double torque_lag_rear = 0.0;
  /// m/s^2, in [1, 1e4]: an a_x beyond it (or not finite) is left out of the averages and
  /// handed on as logged, so the inner estimator's plausibility gate sees it.
  double ax_limit = 50.0;
  /// Engine-order vibration removed from the (averaged) a_x of every inner sample
  /// (vibration_canceller.hpp, the rear wheel speed as placed); off without orders.
  VibrationOptions vibration;

  /// The lag D of the inner estimator, s.
  double lag() const {
    return wheel_speed_age > 0.5 * ax_window ? wheel_speed_age : 0.5 * ax_window;
  }
  /// @throws std::invalid_argument for a value outside its range or not finite.
  void validate() const;
};

/// Statistics of one run (for tests and reports).
struct AlignmentStatistics {
  long placed = 0;   ///< wheel-speed values placed at an earlier sample
  long dropped = 0;  ///< wheel-speed values older than the buffer (no sample to place them at)
};

/// Any estimator with its measurements aligned to the time they describe (rule above).
class AlignedEstimator final : public Estimator {
 public:
  /// @throws std::invalid_argument without an inner estimator or for invalid options.
  AlignedEstimator(std::unique_ptr<Estimator> inner, AlignmentOptions options);
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "aligned"; }
  /// Passed on to the inner estimator (its next sample is at most D older than t).
  void inform(double t, double prior_mean, double prior_sigma) override;

  const Estimator& inner() const { return *inner_; }
  const AlignmentOptions& options() const { return options_; }
  const AlignmentStatistics& statistics() const { return stats_; }
  const VibrationCanceller& canceller() const { return canceller_; }

 private:
  /// A buffered sample: as logged, with the wheel speeds placed at it.
  struct Slot {
    Sample raw;
    double omega1 = 0.0, omega2 = 0.0;  ///< placed wheel speeds (NaN: none)
  };
  Slot& slot(std::size_t i) { return ring_[(head_ + i) % ring_.size()]; }
  void push(const Sample& s);
  void place(double value, double t_arrival, int wheel);
  /// The inner sample of buffered sample i (aligned channels).
  Sample aligned(std::size_t i);
  void popFront();

  std::unique_ptr<Estimator> inner_;
  AlignmentOptions options_;
  AlignmentStatistics stats_;
  VibrationCanceller canceller_;
  /// Torques of the last sample handed on (torque steps for the canceller), NaN before it.
  double handed_t1_ = std::numeric_limits<double>::quiet_NaN();
  double handed_t2_ = std::numeric_limits<double>::quiet_NaN();
  /// Ring buffer of the samples not yet handed on plus those the a_x window still needs
  /// (grown when full, never shrunk: no allocation per sample once it fits).
  std::vector<Slot> ring_;
  std::size_t head_ = 0, size_ = 0;
  std::size_t next_ = 0;  ///< index (in the buffer) of the next sample to hand on
  /// The last logged torques and their time (lag inversion), NaN before the first.
  double logged_t1_ = std::numeric_limits<double>::quiet_NaN();
  double logged_t2_ = std::numeric_limits<double>::quiet_NaN();
  double logged_time_ = 0.0;
  bool started_ = false;
  double last_handed_t_ = 0.0;  ///< time of the last sample handed on
  double last_t_ = 0.0;
  Estimate last_;
};

/// Registers `type: aligned` (keys: inner, alignment {wheel_speed_age, ax_window, torque_break,
/// torque_lag {T1, T2}, ax_limit, vibration {orders, engine_ratio (auto | number), ratio_min,
/// ratio_max, search_window, detection, time_constant, min_frequency, max_speed_age}}).
void registerAlignedEstimator(EstimatorRegistry& registry);

}  // namespace motomu
