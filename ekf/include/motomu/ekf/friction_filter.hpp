#pragma once
/// @file friction_filter.hpp
/// The parts both friction EKFs share, on top of the generic EKF core: input conditioning
/// (sample interval, torque validity, the a_x the loads are computed from), the guarded
/// predict/update step (mu_max bounds, sigma cap, hold, last-good reset) and the counters.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "motomu/ekf/ekf_core.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu::ekf {

/// Running totals of one filter run (what the status column summarises per sample).
struct FilterCounters {
  long updates = 0;       ///< samples processed after initialisation
  long gated = 0;         ///< samples with at least one gated channel or input
  long gated_ax = 0;      ///< a_x rejected (Inf or outside the gate)
  long gated_omega1 = 0;  ///< omega_1 rejected
  long gated_omega2 = 0;  ///< omega_2 rejected
  long bad_torque = 0;    ///< T_1/T_2 non-finite or beyond torque_limit (last valid used)
  long missing = 0;       ///< samples with a NaN measurement channel
  long hold = 0;          ///< samples with mu_max held
  long resets = 0;        ///< non-finite / non-PD result replaced by the last good state
  long gaps = 0;          ///< sample gaps > max_gap (wheel states re-initialised)
  long clamped = 0;       ///< mu_max mean clamped to its bounds
  long switches = 0;      ///< structure hand-overs (ekf-paper)
};

/// What became of one torque sample.
enum class TorqueCondition {
  kUsed,     ///< finite and within torque_limit: the new held value
  kMissing,  ///< NaN: the last valid value is held
  kRejected  ///< +-Inf or beyond torque_limit: the last valid value is held
};

/// A torque channel: finite and |T| <= limit replaces *last, anything else keeps it.
inline TorqueCondition conditionTorque(double raw, double limit, double* last) {
  if (std::isnan(raw)) return TorqueCondition::kMissing;
  if (!std::isfinite(raw) || std::abs(raw) > limit) return TorqueCondition::kRejected;
  *last = raw;
  return TorqueCondition::kUsed;
}

/// The acceleration the loads of the next step are computed from: the previous step's
/// measured a_x (the paper's estimator form, Klinger et al.), 0 before the first.
class AccelerationHold {
 public:
  double ax() const { return ax_prev_; }
  void accept(double ax) { ax_prev_ = ax; }
  void reset() { ax_prev_ = 0.0; }

 private:
  double ax_prev_ = 0.0;
};

/// A wheel speed that can seed a state: finite and |omega| < 1000 rad/s.
inline bool plausibleOmega(double w) { return std::isfinite(w) && std::abs(w) < 1e3; }

/// Initial v_x from the wheel speeds: the mean of the plausible omega_i r_i (>= 0), else 0.
inline double initialSpeed(const Sample& s, const BikeParameters& bike) {
  double sum = 0.0;
  int n = 0;
  if (plausibleOmega(s.omega1)) {
    sum += s.omega1 * bike.radius_front;
    ++n;
  }
  if (plausibleOmega(s.omega2)) {
    sum += s.omega2 * bike.radius_rear;
    ++n;
  }
  return n > 0 ? std::max(sum / n, 0.0) : 0.0;
}

/// Measured slip of a wheel against the estimated speed, or 0 when not measured.
inline double measuredSlip(double omega, double radius, double vx, double v_min) {
  if (!std::isfinite(omega)) return 0.0;
  return longitudinalSlip(omega, radius, vx, v_min);
}

/// Wall time since `start` in microseconds (Estimate::update_us).
inline double microsecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

/// A sample without a usable time stamp (NaN, not after the previous one): nothing to predict,
/// the last estimate is repeated with status `missing`, detail "time".
inline Estimate repeatForMissingTime(const Estimate& last, FilterCounters* counters,
                                     std::chrono::steady_clock::time_point start) {
  ++counters->missing;
  Estimate e = last;
  e.status = EstimateStatus::kMissing;
  e.detail = "time";
  e.update_us = microsecondsSince(start);
  return e;
}

/// The torques acting over the interval (t_prev, t] of one sample.
struct HeldTorques {
  double t1 = 0.0, t2 = 0.0;  ///< N m, front brake and rear drive torque held over the interval
  bool bad = false;           ///< a channel was Inf or beyond the limit (last valid kept)
  bool missing = false;       ///< a channel was NaN (last valid kept)
  TorqueCondition front = TorqueCondition::kUsed;  ///< what became of this sample's T_1
  TorqueCondition rear = TorqueCondition::kUsed;   ///< what became of this sample's T_2
};

/// When each torque channel last had a valid value. A held torque stands for the real one
/// only for a while: a channel without a valid value for longer than a limit (max_gap) is an
/// unknown input, and mu_max, which the torque excites, cannot be estimated.
class TorqueAge {
 public:
  void observe(double t, TorqueCondition front, TorqueCondition rear) {
    if (front == TorqueCondition::kUsed) front_ = t;
    if (rear == TorqueCondition::kUsed) rear_ = t;
  }
  /// Both channels had a valid value within max_age before t.
  bool known(double t, double max_age) const {
    return t - front_ <= max_age && t - rear_ <= max_age;
  }

 private:
  double front_ = -std::numeric_limits<double>::infinity();
  double rear_ = -std::numeric_limits<double>::infinity();
};

/// Zero-order hold, as the plant applies the torques: the interval (t_prev, t] gets the
/// previous sample's torques (*t1, *t2 on entry); this sample's valid torques replace them for
/// the next interval, invalid ones keep the last valid value.
inline HeldTorques holdTorques(const Sample& s, double limit, double* t1, double* t2,
                               FilterCounters* counters) {
  HeldTorques h;
  h.t1 = *t1;
  h.t2 = *t2;
  const TorqueCondition c1 = conditionTorque(s.T1, limit, t1);
  const TorqueCondition c2 = conditionTorque(s.T2, limit, t2);
  h.front = c1;
  h.rear = c2;
  h.bad = c1 == TorqueCondition::kRejected || c2 == TorqueCondition::kRejected;
  h.missing = c1 == TorqueCondition::kMissing || c2 == TorqueCondition::kMissing;
  if (h.bad) ++counters->bad_torque;
  return h;
}

/// Sets state i to `value` with variance `var`, uncorrelated with the others.
template <class State, class Cov>
void reinitialiseState(State& x, Cov& p, int i, double value, double var) {
  x(i) = value;
  p.row(i).setZero();
  p.col(i).setZero();
  p(i, i) = var;
}

/// After a sample gap longer than max_gap (no prediction across it): mu_max kept with its
/// variance grown by q_mu dt (random walk over the gap); v_x restarts from the wheel speeds
/// with vx_sigma0 if any wheel speed is plausible, else keeps its value with q_vx dt added.
/// The caller re-initialises its wheel states from their measurements.
template <class State, class Cov>
void restartAfterGap(State& x, Cov& p, int vx_index, int mu_index, const Sample& s,
                     const BikeParameters& bike, const EkfOptions& o, double dt,
                     FilterCounters* counters) {
  ++counters->gaps;
  p(mu_index, mu_index) += o.q_mu * dt;
  if (plausibleOmega(s.omega1) || plausibleOmega(s.omega2)) {
    reinitialiseState(x, p, vx_index, initialSpeed(s, bike), o.vx_sigma0 * o.vx_sigma0);
  } else {
    p(vx_index, vx_index) += o.q_vx * dt;
  }
}

/// Estimator::inform for a friction filter: before the first sample the prior replaces the
/// initial mu_max / sigma (*mu0, *sigma0, bounded like the state), afterwards the mu_max state
/// (FrictionFilter::setMu). The last estimate shows the prior (repeated for a missing time).
template <class Filter>
void informFilter(Filter& filter, bool initialised, double prior_mean, double prior_sigma,
                  double* mu0, double* sigma0, Estimate* last) {
  const double mean = std::clamp(prior_mean, filter.mu_lo, filter.mu_hi);
  const double var = std::min(prior_sigma * prior_sigma, filter.mu_var_max);
  if (initialised) {
    filter.setMu(mean, var);
  } else {
    *mu0 = mean;
    *sigma0 = std::sqrt(var);
  }
  last->mu_max = mean;
  last->mu_sigma = std::sqrt(var);
}

/// What happened to the time line at a step.
enum class TimeStep {
  kContinuous,  ///< predicted over the interval since the previous sample
  kRestarted    ///< a gap longer than max_gap: no prediction, motion states restarted
};

/// The status of a filter step, in this order: failed ("reset": the last good state was
/// restored; "no-update"), missing "gap" (a restart after a sample gap: the estimate is the
/// restarted one, mu_max with its variance grown over the gap), hold (`hold_detail`), gated,
/// missing, ok. Counts resets.
template <class StepResult>
EstimateStatus stepStatus(const StepResult& res, TimeStep time, bool hold, const char* hold_detail,
                          bool gated, bool missing, const char** detail, FilterCounters* counters) {
  *detail = "";
  if (res.reset) {
    ++counters->resets;
    *detail = "reset";
    return EstimateStatus::kFailed;
  }
  if (!res.report.ok) {
    *detail = "no-update";
    return EstimateStatus::kFailed;
  }
  if (time == TimeStep::kRestarted) {
    *detail = "gap";
    return EstimateStatus::kMissing;
  }
  if (hold) {
    *detail = hold_detail;
    return EstimateStatus::kHold;
  }
  if (gated) return EstimateStatus::kGated;
  if (missing) return EstimateStatus::kMissing;
  return EstimateStatus::kOk;
}

/// The guarded EKF step of one structure (model type). The model parameters (mu_max at
/// Model::kMuIndex, the stiffness coordinates and the accelerometer offset after it, if any)
/// are the last states.
template <class Model>
class FrictionFilter {
 public:
  using Ekf = ExtendedKalmanFilter<Model>;
  using State = typename Ekf::State;
  using Cov = typename Ekf::Cov;
  using Meas = typename Ekf::Meas;
  using MeasCov = typename Ekf::MeasCov;
  static constexpr int kN = Model::kStates;
  static constexpr int kMu = Model::kMuIndex;  ///< mu_max; kMu..kN-1 are the parameters

  struct StepResult {
    UpdateReport report;
    bool reset = false;    ///< non-finite / non-PD result replaced by the last good state
    bool clamped = false;  ///< mu_max mean clamped to its bounds
  };

  Ekf ekf;
  State q_density = State::Zero();  ///< diag of the continuous-time process noise
  MeasCov r = MeasCov::Identity();  ///< measurement noise covariance
  Meas plausible = Meas::Constant(std::numeric_limits<double>::infinity());  ///< |y_i| limits
  double mu_lo = 0.05, mu_hi = 1.6, mu_var_max = 0.64, gate_chi2 = 0.0;
  int gate_reset = 0;  ///< consecutive gate rejections after which a channel is re-admitted
  bool hold_random_walk = true;
  /// States never updated (1): consider states held at their value, their covariance exact.
  State frozen = State::Zero();

  /// Sets the state and the last good state.
  void initialise(const State& x, const Cov& p) {
    ekf.x = x;
    ekf.P = p;
    good_x_ = x;
    good_p_ = p;
  }
  void markGood() {
    good_x_ = ekf.x;
    good_p_ = ekf.P;
  }

  /// Predict over u.dt (Q = diag(q_density) dt, the parameters' random walks paused when
  /// `hold` and !hold_random_walk), then update with y; `hold` zeroes the parameter rows of the
  /// gain so the update cannot move mu_max nor the stiffness (covariance exact: Joseph form).
  /// Afterwards: mu_max mean clamped to [mu_lo, mu_hi] with P kept (a projection of the mean
  /// onto the feasible set; the covariance is left as the unconstrained filter's, which keeps
  /// it PD and lets the filter leave the bound at once when the data say so); the std of
  /// mu_max capped at sqrt(mu_var_max) by scaling its row and column (congruence D P D, PD
  /// preserved, correlations kept); any non-finite or non-PD result is replaced by the last
  /// good state.
  /// States [frozen_from, frozen_to) get a zero gain row in this update (consider states:
  /// their covariance stays exact and is used, their mean is not moved).
  StepResult step(const Model& model, const ModelInput& u, const Meas& y, bool hold,
                  int frozen_from = kN, int frozen_to = kN) {
    StepResult res;
    Cov q = Cov::Zero();
    q.diagonal() = q_density * u.dt;
    if (hold && !hold_random_walk) {
      for (int i = kMu; i < kN; ++i) q(i, i) = 0.0;
    }
    ekf.predict(model, u, q);
    State mask = State::Ones();
    if (hold) {
      for (int i = kMu; i < kN; ++i) mask(i) = 0.0;
    }
    for (int i = std::max(frozen_from, 0); i < std::min(frozen_to, kN); ++i) mask(i) = 0.0;
    for (int i = kMu; i < kN; ++i) {
      if (frozen(i) != 0.0) mask(i) = 0.0;
    }
    // Physically implausible values are outliers whatever the filter thinks: +Inf -> gated.
    // A channel the chi-square gate has rejected gate_reset times in a row is not an outlier
    // but a filter that has lost the track: its next plausible value bypasses the gate.
    Meas ym = y;
    unsigned bypass = 0;
    for (int i = 0; i < Ekf::kM; ++i) {
      if (std::isfinite(ym(i)) && std::abs(ym(i)) > plausible(i)) {
        ym(i) = std::numeric_limits<double>::infinity();
      }
      if (gate_reset > 0 && consecutive_gated_[i] >= gate_reset) bypass |= 1u << i;
    }
    res.report = ekf.update(model, u, ym, r, gate_chi2, mask, bypass);
    for (int i = 0; i < Ekf::kM; ++i) {
      const unsigned bit = 1u << i;
      const bool chi2_rejected = (res.report.gated & bit) && std::isfinite(ym(i));
      if (chi2_rejected) {
        ++consecutive_gated_[i];
      } else if (res.report.used & bit) {
        if (bypass & bit) ++readmitted;
        consecutive_gated_[i] = 0;
      }
    }
    double& mu = ekf.x(kMu);
    if (mu < mu_lo || mu > mu_hi) {
      mu = std::clamp(mu, mu_lo, mu_hi);
      res.clamped = true;
    }
    if (ekf.P(kMu, kMu) > mu_var_max) {
      const double s = std::sqrt(mu_var_max / ekf.P(kMu, kMu));
      ekf.P.row(kMu) *= s;
      ekf.P.col(kMu) *= s;
    }
    if (!healthy()) {
      ekf.x = good_x_;
      ekf.P = good_p_;
      res.reset = true;
    } else {
      markGood();
    }
    return res;
  }

  /// Finite state, finite and positive-definite covariance.
  bool healthy() const {
    if (!ekf.x.allFinite() || !ekf.P.allFinite()) return false;
    return Eigen::LLT<Cov>(ekf.P).info() == Eigen::Success;
  }

  /// Replaces the belief about mu_max: mean clamped to [mu_lo, mu_hi], variance capped at
  /// mu_var_max, uncorrelated with the other states (their block is kept). Also the new last
  /// good state.
  void setMu(double mean, double var) {
    reinitialiseState(ekf.x, ekf.P, kMu, std::clamp(mean, mu_lo, mu_hi), std::min(var, mu_var_max));
    markGood();
  }

  /// Forget the gate history (e.g. after a structure hand-over).
  void resetGateHistory() {
    for (int& c : consecutive_gated_) c = 0;
  }

  long readmitted = 0;  ///< channel values that bypassed the gate after gate_reset rejections

  double mu() const { return ekf.x(kMu); }
  double muSigma() const { return std::sqrt(std::max(ekf.P(kMu, kMu), 0.0)); }

 private:
  State good_x_ = State::Zero();
  Cov good_p_ = Cov::Identity();
  int consecutive_gated_[Ekf::kM] = {};
};

}  // namespace motomu::ekf
