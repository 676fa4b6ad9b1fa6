#pragma once
/// @file friction_ekf.hpp
/// The two friction-potential EKFs behind the estimator contract:
///  - PaperEkf ("ekf-paper"): the switching EKF of Klinger et al. (single-wheel structures for
///    driving and front braking, hand-over rule below);
///  - JointEkf ("ekf"): one four-state EKF over every phase.
/// docs/ekf.md describes the models, the rules and the measured limits.

#include <chrono>
#include <string_view>

#include "motomu/ekf/friction_filter.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/models/estimator.hpp"
#include "motomu/models/estimator_factory.hpp"

namespace motomu::ekf {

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
class PaperEkf final : public Estimator {
 public:
  enum class Mode { kCoast, kDrive, kBrake };

  PaperEkf(const EstimatorModel& model, const EkfOptions& options);
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "ekf-paper"; }
  /// Sets the mu_max state's mean and variance, clearing its cross covariances (v_x, omega
  /// keep theirs); before the first sample it replaces mu0 / mu_sigma0.
  void inform(double t, double prior_mean, double prior_sigma) override;

  Mode mode() const { return mode_; }
  Wheel activeWheel() const { return active_; }
  const FilterCounters& counters() const { return counters_; }
  const EkfOptions& options() const { return options_; }
  /// The filter state [v_x, omega_active, mu_max] and covariance.
  const FrictionFilter<SingleWheelModel>& filter() const { return filter_; }

 private:
  const SingleWheelModel& model(Wheel w) const { return w == Wheel::kFront ? front_ : rear_; }
  void initialise(const Sample& s);
  void handOver(Wheel to, const Sample& s);
  Mode selectMode(double t1, double t2) const;
  Estimate finish(const Sample& s, EstimateStatus status, const char* detail,
                  std::chrono::steady_clock::time_point start);

  EkfOptions options_;
  SingleWheelModel front_, rear_;
  BikeParameters bike_;
  double v_min_;
  FrictionFilter<SingleWheelModel> filter_;
  AccelerationHold inputs_;  ///< a_x of the next step's loads
  TorqueAge torque_age_;     ///< when T_1, T_2 were last valid
  FilterCounters counters_;
  Mode mode_ = Mode::kCoast;
  Wheel active_ = Wheel::kRear;
  bool initialised_ = false;
  double t_prev_ = 0.0;
  double t1_ = 0.0, t2_ = 0.0;   ///< last valid torques
  double omega_other_ = 0.0;     ///< last valid measurement of the inactive wheel
  double switch_time_ = -1e300;  ///< time of the last hand-over
  Estimate last_;
};

/// The joint four-state EKF: states [v_x, omega_1, omega_2, mu_max], inputs T_1, T_2,
/// measurements [a_x, omega_1, omega_2], running through every phase. mu_max is held (status
/// hold) below v_hold and while a wheel is locked or spinning (|kappa_meas| > lock_slip).
class JointEkf final : public Estimator {
 public:
  JointEkf(const EstimatorModel& model, const EkfOptions& options);
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "ekf"; }
  /// As PaperEkf::inform.
  void inform(double t, double prior_mean, double prior_sigma) override;

  const FilterCounters& counters() const { return counters_; }
  const EkfOptions& options() const { return options_; }
  const FrictionFilter<JointModel>& filter() const { return filter_; }

 private:
  void initialise(const Sample& s);
  Estimate finish(const Sample& s, EstimateStatus status, const char* detail,
                  std::chrono::steady_clock::time_point start);

  EkfOptions options_;
  JointModel model_;
  BikeParameters bike_;
  double v_min_;
  FrictionFilter<JointModel> filter_;
  AccelerationHold inputs_;  ///< a_x of the next step's loads
  TorqueAge torque_age_;     ///< when T_1, T_2 were last valid
  FilterCounters counters_;
  bool initialised_ = false;
  double t_prev_ = 0.0;
  double t1_ = 0.0, t2_ = 0.0;
  Estimate last_;
};

}  // namespace motomu::ekf
