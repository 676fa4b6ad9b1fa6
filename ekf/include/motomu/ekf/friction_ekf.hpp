#pragma once
/// @file friction_ekf.hpp
/// The two friction-potential EKFs behind the estimator contract:
///  - PaperEkf ("ekf-paper"): the switching EKF of Klinger et al. (single-wheel structures for
///    driving and front braking, hand-over rule below);
///  - JointEkf ("ekf"): one four-state EKF over every phase.
/// docs/ekf.md describes the models, the rules and the measured limits.

#include <chrono>
#include <memory>
#include <optional>
#include <string_view>

#include "motomu/ekf/friction_filter.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::ekf {

/// The plumbing both friction EKFs share around their filter step: the common filter
/// settings, the start of an update (initialisation, time checks, torque hold and age), the
/// a_x of the next step's loads, the estimate of a step and Estimator::inform. Each filter's
/// update() keeps only its own structure (state layout, hold rules, status details).
template <class Model>
class FrictionEkfBase : public Estimator {
 public:
  /// Sets the mu_max state's mean and variance, clearing its cross covariances (the other
  /// states keep theirs); before the first sample it replaces mu0 / mu_sigma0.
  void inform(double t, double prior_mean, double prior_sigma) override {
    checkPrior(t, prior_mean, prior_sigma);
    informFilter(filter_, initialised_, prior_mean, prior_sigma, &options_.mu0, &options_.mu_sigma0,
                 &last_);
  }

  const FilterCounters& counters() const { return counters_; }
  const EkfOptions& options() const { return options_; }
  /// The filter state (mu_max at FrictionFilter::kMu) and covariance.
  const FrictionFilter<Model>& filter() const { return filter_; }

 protected:
  /// What the start of an update found for the interval (t_prev, t] of a sample.
  struct Interval {
    double dt = 0.0;              ///< s since the previous sample
    HeldTorques torques;          ///< torques held over the interval
    bool torque_unknown = false;  ///< a torque held longer than max_gap: mu_max is held
  };

  /// Validates the options (@throws InputError) and sets the filter's shared settings: mu_max
  /// bounds and sigma cap, gate, random walk while held. The caller sets q_density, r and the
  /// plausibility limits of its layout.
  FrictionEkfBase(const EstimatorModel& model, const EkfOptions& options, EkfVariant variant)
      : options_(options), bike_(model.bike), v_min_(model.v_min) {
    options_.validate(variant);
    filter_.mu_lo = options_.mu_lower;
    filter_.mu_hi = options_.mu_upper;
    filter_.mu_var_max = options_.mu_sigma_max * options_.mu_sigma_max;
    filter_.gate_chi2 = options_.gate_chi2;
    filter_.gate_reset = options_.gate_reset;
    filter_.hold_random_walk = options_.hold_random_walk;
    last_.mu_max = options_.mu0;
    last_.mu_sigma = options_.mu_sigma0;
    last_.status = EstimateStatus::kMissing;
  }

  /// The first sample's torques become the held ones (their age starts now).
  void initialiseTorques(const Sample& s) {
    torque_age_ = TorqueAge();
    torque_age_.observe(s.t, conditionTorque(s.T1, options_.torque_limit, &t1_),
                        conditionTorque(s.T2, options_.torque_limit, &t2_));
  }
  /// Starts the filter at sample s with state x and covariance p.
  void startFilter(const Sample& s, const typename FrictionFilter<Model>::State& x,
                   const typename FrictionFilter<Model>::Cov& p) {
    filter_.initialise(x, p);
    inputs_.reset();
    t_prev_ = s.t;
    initialised_ = true;
  }

  /// The start of update(): the first sample with a finite time initialises the filter
  /// (returned: its estimate); a sample without a usable time repeats the last estimate
  /// (returned, status missing "time"). Otherwise fills *iv (zero-order hold of the torques,
  /// their age) and returns nothing: the caller runs its step.
  std::optional<Estimate> begin(const Sample& s, std::chrono::steady_clock::time_point start,
                                Interval* iv) {
    if (!initialised_ || !std::isfinite(s.t) || s.t <= t_prev_) {
      if (!initialised_ && std::isfinite(s.t)) {
        initialise(s);
        return finish(s, EstimateStatus::kOk, "", start);
      }
      return repeatForMissingTime(last_, &counters_, start);
    }
    iv->dt = s.t - t_prev_;
    t_prev_ = s.t;
    ++counters_.updates;
    // Zero-order hold: the previous sample's torques act over (t_prev, t] (holdTorques).
    iv->torques = holdTorques(s, options_.torque_limit, &t1_, &t2_, &counters_);
    torque_age_.observe(s.t, iv->torques.front, iv->torques.rear);
    // A torque held longer than max_gap is an unknown input: mu_max is held (status hold).
    iv->torque_unknown = !torque_age_.known(s.t, options_.max_gap);
    return std::nullopt;
  }

  /// After the step: the next step's loads use this sample's measured a_x (the paper's rule)
  /// whenever it is plausible, also when the gate rejected it for the state update: the gate
  /// fires exactly at torque steps, where stale loads would bias mu_max (a spike is bounded by
  /// ax_limit and the load clamp). Counts a gated a_x and a clamped mu_max.
  template <class StepResult>
  void afterStep(const Sample& s, const StepResult& res, unsigned ax_bit) {
    if (std::isfinite(s.ax) && std::abs(s.ax) <= options_.ax_limit) inputs_.accept(s.ax);
    if (res.report.gated & ax_bit) ++counters_.gated_ax;
    if (res.clamped) ++counters_.clamped;
  }

  /// The estimate of this step (mu_max and its sigma from the filter, v_x and the wheel
  /// speeds by wheelSpeeds()), also kept as the last one.
  Estimate finish(const Sample& s, EstimateStatus status, const char* detail,
                  std::chrono::steady_clock::time_point start) {
    Estimate e;
    e.t = s.t;
    e.mu_max = filter_.mu();
    e.mu_sigma = filter_.muSigma();
    wheelSpeeds(&e);
    e.status = status;
    e.detail = detail;
    e.update_us = microsecondsSince(start);
    last_ = e;
    return e;
  }

  EkfOptions options_;
  BikeParameters bike_;
  double v_min_;
  FrictionFilter<Model> filter_;
  AccelerationHold inputs_;  ///< a_x of the next step's loads
  TorqueAge torque_age_;     ///< when T_1, T_2 were last valid
  FilterCounters counters_;
  bool initialised_ = false;
  double t_prev_ = 0.0;
  double t1_ = 0.0, t2_ = 0.0;  ///< last valid torques
  Estimate last_;

 private:
  /// Starts the filter from the first sample (initialiseTorques, startFilter).
  virtual void initialise(const Sample& s) = 0;
  /// v_x, omega_1, omega_2 of the estimate from the filter state.
  virtual void wheelSpeeds(Estimate* e) const = 0;
};

/// The paper's switching EKF.
///
/// Structure selection from the (valid) torques with hysteresis: the active structure stays
/// while its torque magnitude exceeds `torque_off`; otherwise the rear (drive) structure is
/// chosen when |T_2| > torque_on, else the front (brake) structure when |T_1| > torque_on (if
/// both exceed it, the larger |T_i| wins), else the filter coasts.
/// Hand-over (wheel A -> B): v_x and mu_max and their 2x2 covariance block (incl. the cross
/// covariance) are kept; omega_B starts from its measurement with the measurement variance
/// (or v_x / r_B with variance P_vv / r_B^2 + omega_sigma0^2 when not measured), uncorrelated.
/// For switch_hold s after a hand-over mu_max is held and a_x is not used (the released wheel
/// still carries its slip, a force the new structure does not model; status hold "switch").
/// Coasting (neither torque): the last structure keeps running with its (small) measured
/// torque, so v_x follows drag and the free-rolling wheel's speed; mu_max is held (zero gain
/// row, status hold); its random walk continues if hold_random_walk.
class PaperEkf final : public FrictionEkfBase<SingleWheelModel> {
 public:
  enum class Mode { kCoast, kDrive, kBrake };

  PaperEkf(const EstimatorModel& model, const EkfOptions& options);
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "ekf-paper"; }

  Mode mode() const { return mode_; }
  Wheel activeWheel() const { return active_; }

 private:
  const SingleWheelModel& model(Wheel w) const { return w == Wheel::kFront ? front_ : rear_; }
  void initialise(const Sample& s) override;
  void wheelSpeeds(Estimate* e) const override;
  void handOver(Wheel to, const Sample& s);
  Mode selectMode(double t1, double t2) const;

  SingleWheelModel front_, rear_;
  Mode mode_ = Mode::kCoast;
  Wheel active_ = Wheel::kRear;
  double omega_other_ = 0.0;     ///< last valid measurement of the inactive wheel
  double switch_time_ = -1e300;  ///< time of the last hand-over
};

/// The joint EKF: states [v_x, omega_1, omega_2, mu_max] and NK slip stiffness coordinates
/// (JointModelT; NK = options.slip_stiffness.count()), inputs T_1, T_2, measurements
/// [a_x, omega_1, omega_2], running through every phase. mu_max (and the stiffness) is held
/// (status hold) below v_hold and while a wheel is locked or spinning (|kappa_meas| >
/// lock_slip). The stiffness coordinate s has the random walk q / (dk/ds)^2 (k's own random
/// walk is q); its prior is k = 1 with std sigma0. The sensor and road errors E follow
/// (ErrorStates: none, the accelerometer offset b, or b, gamma, rho, c_1, c_2), each with prior
/// mean at its nominal value, std sigma0 and random walk q of its option block; one that is
/// `fixed` in the full layout is a consider state (std 1e-9, never updated); an estimated one
/// with learn_below is a consider state in the samples whose utilisation |a_x| / (g mu_hat)
/// exceeds it. The loads come from the previous sample's a_x - b.
template <int NK, ErrorStates E = ErrorStates::kNone>
class JointEkfT final : public FrictionEkfBase<JointModelT<NK, E>> {
 public:
  /// @throws InputError for invalid options; std::invalid_argument if
  /// options.slip_stiffness.count() != NK or the error options ask for another layout than E
  /// (makeJointEkf picks the right one).
  JointEkfT(const EstimatorModel& model, const EkfOptions& options);
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "ekf"; }

  /// Stiffness scale i (0: front or shared, 1: rear) and its std (delta method), or 1 and 0
  /// when not estimated.
  double stiffness(int i) const;
  double stiffnessSigma(int i) const;
  /// The accelerometer offset b (m/s^2) and its std, or 0 and 0 when not estimated.
  double axOffset() const;
  double axOffsetSigma() const;
  /// Sensor or road error i (theta::kAxOffset + i: b, gamma, rho, c_1, c_2) and its std, or
  /// the nominal value and 0 when not in the state.
  double error(int i) const;
  double errorSigma(int i) const;
  /// Estimator::setSlowParameters: the given k_1, k_2 (only with the presumed stiffness, NK =
  /// 0) and errors b, rho, c_i (those the options do not estimate: in the full layout the
  /// consider state takes the value) become the model's known values. False, changing
  /// nothing, when a given entry is estimated by this filter.
  bool setSlowParameters(const SlowParameters& p) override;

 private:
  using Base = FrictionEkfBase<JointModelT<NK, E>>;
  void initialise(const Sample& s) override;
  void wheelSpeeds(Estimate* e) const override;

  JointModelT<NK, E> model_;
  /// The consider states of the options (fixed errors of the full layout): 1, else 0.
  typename FrictionFilter<JointModelT<NK, E>>::State fixed_;
};

/// The error layout the options ask for: kAll when grade, radius_scale or torque_scale is
/// estimated, else kAxOffset when the offset is, else kNone.
ErrorStates errorStates(const EstimatorOptions& options);

/// The joint EKF with the presumed slip stiffness (four states).
using JointEkf = JointEkfT<0>;

/// The joint EKF for options.slip_stiffness (fixed, one shared k, or k per tyre) and the
/// sensor and road error options (errorStates).
std::unique_ptr<Estimator> makeJointEkf(const EstimatorModel& model, const EkfOptions& options);

}  // namespace motomu::ekf
