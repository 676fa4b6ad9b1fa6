#pragma once
/// @file estimator.hpp
/// The estimator contract shared by every friction-potential estimator (EKF, MHE, ...).
/// The harness only ever sees this interface; estimators never see truth columns.

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace motomu {

/// One measurement sample as a production bike provides it. NaN = not measured this step.
struct Sample {
  double t = 0.0;       ///< s
  double T1 = 0.0;      ///< front (brake) torque, N m (< 0 braking)
  double T2 = 0.0;      ///< rear (drive) torque, N m (> 0 driving)
  double ax = 0.0;      ///< longitudinal acceleration, m/s^2
  double omega1 = 0.0;  ///< front wheel speed, rad/s
  double omega2 = 0.0;  ///< rear wheel speed, rad/s
};

/// Short status words written to estimate logs.
enum class EstimateStatus {
  kOk,       ///< normal update
  kGated,    ///< at least one measurement rejected by the innovation gate
  kHold,     ///< mu_max held (standstill, wheel lock, no excitation information)
  kMissing,  ///< measurements missing, predict only
  kFailed,   ///< solver failure; previous estimate propagated
  kTimeout,  ///< compute budget exceeded; previous estimate propagated
};
const char* toString(EstimateStatus s);

/// The estimator's answer after one sample.
struct Estimate {
  double t = 0.0;
  double mu_max = std::numeric_limits<double>::quiet_NaN();
  double mu_sigma = std::numeric_limits<double>::quiet_NaN();
  double vx = 0.0, omega1 = 0.0, omega2 = 0.0;  ///< estimated states (unestimated: measured)
  EstimateStatus status = EstimateStatus::kOk;
  std::string detail;      ///< optional: solver status text etc. (empty when ok)
  double update_us = 0.0;  ///< wall time of this update, microseconds
  int iterations = 0;      ///< solver iterations (0 for filters)
};

/// One instance per run; not shared between threads. `update` is causal.
class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual Estimate update(const Sample& sample) = 0;
  /// The registered type ("ekf-paper", "ekf", "mhe"). A config's display name (`name:`) is
  /// the caller's (suites, `motomu estimate`); it does not change the estimator.
  virtual std::string_view name() const = 0;
};

inline bool isFiniteSample(double v) { return std::isfinite(v); }

}  // namespace motomu
