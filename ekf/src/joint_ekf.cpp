/// @file joint_ekf.cpp
/// The joint four-state friction EKF ("ekf"); rules in friction_ekf.hpp / docs/ekf.md.
#include <algorithm>
#include <cmath>

#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {

JointEkf::JointEkf(const EstimatorModel& model, const EkfOptions& options)
    : options_(options),
      model_(FrictionModel(model, options.modelSettings())),
      bike_(model.bike),
      v_min_(model.v_min),
      inputs_() {
  options_.validate(EkfVariant::kJoint);
  filter_.q_density << options_.q_vx, options_.q_omega, options_.q_omega, options_.q_mu;
  filter_.r.setZero();
  filter_.r(joint::kAx, joint::kAx) = options_.sigma_ax * options_.sigma_ax;
  filter_.r(joint::kOmega1Meas, joint::kOmega1Meas) = options_.sigma_omega1 * options_.sigma_omega1;
  filter_.r(joint::kOmega2Meas, joint::kOmega2Meas) = options_.sigma_omega2 * options_.sigma_omega2;
  filter_.mu_lo = options_.mu_lower;
  filter_.mu_hi = options_.mu_upper;
  filter_.mu_var_max = options_.mu_sigma_max * options_.mu_sigma_max;
  filter_.gate_chi2 = options_.gate_chi2;
  filter_.gate_reset = options_.gate_reset;
  filter_.plausible << options_.ax_limit, options_.omega_limit, options_.omega_limit;
  filter_.hold_random_walk = options_.hold_random_walk;
  last_.mu_max = options_.mu0;
  last_.mu_sigma = options_.mu_sigma0;
  last_.status = EstimateStatus::kMissing;
}

void JointEkf::initialise(const Sample& s) {
  const double v0 = initialSpeed(s, bike_);
  torque_age_ = TorqueAge();
  torque_age_.observe(s.t, conditionTorque(s.T1, options_.torque_limit, &t1_),
                      conditionTorque(s.T2, options_.torque_limit, &t2_));
  JointModel::StateT<double> x;
  x << v0, plausibleOmega(s.omega1) ? s.omega1 : v0 / bike_.radius_front,
      plausibleOmega(s.omega2) ? s.omega2 : v0 / bike_.radius_rear, options_.mu0;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double sw = options_.omega_sigma0 * options_.omega_sigma0;
  p.diagonal() << options_.vx_sigma0 * options_.vx_sigma0, sw, sw,
      options_.mu_sigma0 * options_.mu_sigma0;
  filter_.initialise(x, p);
  inputs_.reset();
  t_prev_ = s.t;
  initialised_ = true;
}

Estimate JointEkf::finish(const Sample& s, EstimateStatus status, const char* detail,
                          std::chrono::steady_clock::time_point start) {
  Estimate e;
  e.t = s.t;
  e.mu_max = filter_.mu();
  e.mu_sigma = filter_.muSigma();
  e.vx = filter_.ekf.x(joint::kVx);
  e.omega1 = filter_.ekf.x(joint::kOmega1);
  e.omega2 = filter_.ekf.x(joint::kOmega2);
  e.status = status;
  e.detail = detail;
  e.update_us = microsecondsSince(start);
  last_ = e;
  return e;
}

void JointEkf::inform(double t, double prior_mean, double prior_sigma) {
  checkPrior(t, prior_mean, prior_sigma);
  informFilter(filter_, initialised_, prior_mean, prior_sigma, &options_.mu0, &options_.mu_sigma0,
               &last_);
}

Estimate JointEkf::update(const Sample& s) {
  const auto start = std::chrono::steady_clock::now();
  if (!initialised_ || !std::isfinite(s.t) || s.t <= t_prev_) {
    if (!initialised_ && std::isfinite(s.t)) {
      initialise(s);
      return finish(s, EstimateStatus::kOk, "", start);
    }
    return repeatForMissingTime(last_, &counters_, start);
  }
  double dt = s.t - t_prev_;
  t_prev_ = s.t;
  ++counters_.updates;

  // Zero-order hold: the previous sample's torques act over (t_prev, t] (holdTorques).
  const HeldTorques torques = holdTorques(s, options_.torque_limit, &t1_, &t2_, &counters_);
  torque_age_.observe(s.t, torques.front, torques.rear);
  // A torque held longer than max_gap is an unknown input: mu_max is held (status hold).
  const bool torque_unknown = !torque_age_.known(s.t, options_.max_gap);

  TimeStep time = TimeStep::kContinuous;
  if (dt > options_.max_gap) {
    time = TimeStep::kRestarted;
    // No prediction across a long gap (restartAfterGap); the wheel states restart from their
    // measurements, uncorrelated.
    auto& x = filter_.ekf.x;
    auto& p = filter_.ekf.P;
    restartAfterGap(x, p, joint::kVx, joint::kMu, s, bike_, options_, dt, &counters_);
    const double w[2] = {s.omega1, s.omega2};
    const int idx[2] = {joint::kOmega1, joint::kOmega2};
    const int meas[2] = {joint::kOmega1Meas, joint::kOmega2Meas};
    for (int i = 0; i < 2; ++i) {
      if (plausibleOmega(w[i])) reinitialiseState(x, p, idx[i], w[i], filter_.r(meas[i], meas[i]));
    }
    dt = 0.0;
  }

  ModelInput u;
  u.dt = dt;
  u.torques = {torques.t1, torques.t2};
  const double vx = filter_.ekf.x(joint::kVx);
  u.op = model_.model().operatingPoint(inputs_.ax(), vx);
  u.substeps = model_.model().substeps(dt, model_.slipRate(u, vx));

  const bool standstill = vx < options_.v_hold;
  const bool locked =
      std::abs(measuredSlip(s.omega1, bike_.radius_front, vx, v_min_)) > options_.lock_slip ||
      std::abs(measuredSlip(s.omega2, bike_.radius_rear, vx, v_min_)) > options_.lock_slip;
  const bool hold = standstill || locked || torque_unknown;
  if (hold) ++counters_.hold;

  JointModel::MeasT<double> y;
  y << s.ax, s.omega1, s.omega2;
  const auto res = filter_.step(model_, u, y, hold);
  const unsigned ax_bit = 1u << joint::kAx;
  // The next step's loads use this sample's measured a_x (the paper's rule) whenever it is
  // plausible, also when the gate rejected it for the state update: the gate fires exactly at
  // torque steps, where stale loads would bias mu_max (a spike is bounded by ax_limit and the
  // load clamp).
  if (std::isfinite(s.ax) && std::abs(s.ax) <= options_.ax_limit) inputs_.accept(s.ax);
  if (res.report.gated & ax_bit) ++counters_.gated_ax;
  if (res.report.gated & (1u << joint::kOmega1Meas)) ++counters_.gated_omega1;
  if (res.report.gated & (1u << joint::kOmega2Meas)) ++counters_.gated_omega2;
  if (res.report.missing) ++counters_.missing;
  if (res.clamped) ++counters_.clamped;
  const bool gated = res.report.gated || torques.bad;
  if (gated) ++counters_.gated;

  const char* detail = "";
  const EstimateStatus status =
      stepStatus(res, time, hold, torque_unknown ? "torque" : (standstill ? "standstill" : "lock"),
                 gated, res.report.missing || torques.missing, &detail, &counters_);
  return finish(s, status, detail, start);
}

}  // namespace motomu::ekf
