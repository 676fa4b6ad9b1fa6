#pragma once
/// @file estimator.hpp
/// The estimator contract shared by every friction-potential estimator (EKF, MHE, ...).
/// The harness only ever sees this interface; estimators never see truth columns.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

#include "motomu/estimation/sample.hpp"

namespace motomu {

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
  /// Estimated slip stiffness scales k (K_x -> k K_x of the presumed tyre): 0 = not estimated
  /// (the presumed stiffness), 1 = one k for both tyres (stiffness[0]), 2 = k_1, k_2.
  int stiffness_count = 0;
  double stiffness[2] = {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::quiet_NaN()};
  double stiffness_sigma[2] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::quiet_NaN()};
  /// Every estimated k has its std at or below the option learned_sigma: the data have
  /// taught it (false while the slip stayed where it cannot be told from mu_max).
  bool stiffness_learned = false;
  /// The accelerometer offset b (a_x = dv_x/dt + b) is estimated; then ax_offset (m/s^2) and
  /// its std ax_offset_sigma (both 0 otherwise).
  bool ax_offset_estimated = false;
  double ax_offset = 0.0;
  double ax_offset_sigma = 0.0;
  /// A sensor or road error beyond the offset (EstimatorOptions: grade, radius_scale,
  /// torque_scale): estimated or not, its value and std (nominal value and 0 when not).
  struct ErrorEstimate {
    bool estimated = false;
    double value = 0.0;
    double sigma = 0.0;
  };
  ErrorEstimate grade;                                ///< gamma = g sin(grade), m/s^2
  ErrorEstimate radius_scale{false, 1.0, 0.0};        ///< rho: rear rolling radius / presumed
  ErrorEstimate torque_scale_front{false, 1.0, 0.0};  ///< c_1: front wheel torque / logged
  ErrorEstimate torque_scale_rear{false, 1.0, 0.0};   ///< c_2: rear wheel torque / logged

  /// Reports sensor or road error i as estimated with its value and std, i in the order of
  /// the shared model's theta from theta::kAxOffset on (0 b, 1 gamma, 2 rho, 3 c_1, 4 c_2).
  void setEstimatedError(int i, double value, double sigma) {
    if (i == 0) {
      ax_offset_estimated = true;
      ax_offset = value;
      ax_offset_sigma = sigma;
      return;
    }
    ErrorEstimate* const errors[] = {&grade, &radius_scale, &torque_scale_front,
                                     &torque_scale_rear};
    if (i >= 1 && i <= 4) *errors[i - 1] = {true, value, sigma};
  }
};

/// The slow unknowns of the shared estimator model (models/friction_model.hpp, theta entries
/// k_1, k_2, b, rho, c_1, c_2) as a slow estimator hands them to a fast one
/// (Estimator::setSlowParameters; docs/two_timescale.md). An entry not `given` is left to the
/// fast estimator's own configuration.
struct SlowParameters {
  enum Index : int {
    kStiffnessFront = 0,    ///< k_1: front tyre slip stiffness / presumed (theta::kStiffnessFront)
    kStiffnessRear = 1,     ///< k_2: rear tyre slip stiffness / presumed
    kAxOffset = 2,          ///< b, m/s^2: a_x = dv_x/dt + gamma + b
    kRadiusScale = 3,       ///< rho: rear rolling radius / presumed
    kTorqueScaleFront = 4,  ///< c_1: front wheel torque / logged
    kTorqueScaleRear = 5,   ///< c_2: rear wheel torque / logged
    kCount = 6
  };
  /// The values, nominal by default (k = rho = c = 1, b = 0).
  double value[kCount] = {1.0, 1.0, 0.0, 1.0, 1.0, 1.0};
  /// Which entries are given (the others keep the estimator's own handling).
  bool given[kCount] = {false, false, false, false, false, false};

  /// Sets entry i to v and marks it given.
  void set(int i, double v) {
    value[i] = v;
    given[i] = true;
  }
  /// The nominal value of entry i (0 for the offset, 1 for the scales).
  static double nominal(int i) { return i == kAxOffset ? 0.0 : 1.0; }
};

/// One instance per run; not shared between threads. `update` is causal.
class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual Estimate update(const Sample& sample) = 0;
  /// The registered type ("ekf-paper", "ekf", "mhe", "full-information", "aligned", "fused";
  /// EstimatorRegistry::types() lists them). A config's display name (`name:`) is
  /// the caller's (suites, `motomu estimate`); it does not change the estimator.
  virtual std::string_view name() const = 0;
  /// External information about the friction potential at time `t` (s), e.g. the prior of a
  /// road condition a wetness sensor has just recognised: mu_max ~ N(prior_mean,
  /// prior_sigma^2), independent of everything the estimator has learnt so far. An estimator
  /// with a mu_max state replaces its belief about mu_max by this prior (the mean clamped to
  /// its bounds, the sigma to its cap) and goes on refining it from the measurements; the next
  /// estimate starts from the prior. The information applies from the next update on (t is
  /// the time it refers to; it must not lie after the next sample). Before the first sample it
  /// replaces the configured initial mu_max and its sigma.
  /// Default: ignored, for estimators that have no mu_max belief to replace.
  /// @throws std::invalid_argument if t or prior_mean is not finite or prior_sigma <= 0.
  virtual void inform(double t, double prior_mean, double prior_sigma) {
    checkPrior(t, prior_mean, prior_sigma);
  }
  /// Takes the given entries of `p` as known constants of its model from the next update on
  /// (a two-timescale wrapper's slow estimate; before the first sample it replaces the
  /// nominal values). Entries not given keep their handling. Returns false, changing nothing,
  /// when the estimator cannot take them: its model has no such entry, or its own options
  /// estimate a given entry (e.g. `slip_stiffness: {mode: estimate}` and k given).
  /// Default: false (unsupported). The joint EKF (`ekf`) and the MHE (`mhe`) support it.
  /// @throws std::invalid_argument if a given value is not finite, a scale not > 0.
  virtual bool setSlowParameters(const SlowParameters& p) {
    checkSlowParameters(p);
    return false;
  }

 protected:
  /// The argument check of inform(); every override calls it first.
  /// @throws std::invalid_argument as inform().
  static void checkPrior(double t, double prior_mean, double prior_sigma) {
    if (!std::isfinite(t) || !std::isfinite(prior_mean) || !std::isfinite(prior_sigma) ||
        !(prior_sigma > 0.0)) {
      throw std::invalid_argument(
          "Estimator::inform: t and prior_mean must be finite and "
          "prior_sigma finite and > 0");
    }
  }
  /// The argument check of setSlowParameters(); every override calls it first.
  /// @throws std::invalid_argument as setSlowParameters().
  static void checkSlowParameters(const SlowParameters& p) {
    for (int i = 0; i < SlowParameters::kCount; ++i) {
      if (!p.given[i]) continue;
      if (!std::isfinite(p.value[i]) || (i != SlowParameters::kAxOffset && !(p.value[i] > 0.0))) {
        throw std::invalid_argument(
            "Estimator::setSlowParameters: values must be finite and the scales > 0");
      }
    }
  }
};

inline bool isFiniteSample(double v) { return std::isfinite(v); }

}  // namespace motomu
