/// @file joint_ekf.cpp
/// The joint four-state friction EKF ("ekf"); rules in friction_ekf.hpp / docs/ekf.md.
#include <algorithm>
#include <cmath>

#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {

JointEkf::JointEkf(const EstimatorModel& model, const EkfOptions& options)
    : FrictionEkfBase(model, options, EkfVariant::kJoint),
      model_(FrictionModel(model, options.modelSettings())) {
  filter_.q_density << options_.q_vx, options_.q_omega, options_.q_omega, options_.q_mu;
  filter_.r.setZero();
  filter_.r(joint::kAx, joint::kAx) = options_.sigma_ax * options_.sigma_ax;
  filter_.r(joint::kOmega1Meas, joint::kOmega1Meas) = options_.sigma_omega1 * options_.sigma_omega1;
  filter_.r(joint::kOmega2Meas, joint::kOmega2Meas) = options_.sigma_omega2 * options_.sigma_omega2;
  filter_.plausible << options_.ax_limit, options_.omega_limit, options_.omega_limit;
}

void JointEkf::initialise(const Sample& s) {
  const double v0 = initialSpeed(s, bike_);
  initialiseTorques(s);
  JointModel::StateT<double> x;
  x << v0, plausibleOmega(s.omega1) ? s.omega1 : v0 / bike_.radius_front,
      plausibleOmega(s.omega2) ? s.omega2 : v0 / bike_.radius_rear, options_.mu0;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double sw = options_.omega_sigma0 * options_.omega_sigma0;
  p.diagonal() << options_.vx_sigma0 * options_.vx_sigma0, sw, sw,
      options_.mu_sigma0 * options_.mu_sigma0;
  startFilter(s, x, p);
}

void JointEkf::wheelSpeeds(Estimate* e) const {
  e->vx = filter_.ekf.x(joint::kVx);
  e->omega1 = filter_.ekf.x(joint::kOmega1);
  e->omega2 = filter_.ekf.x(joint::kOmega2);
}

Estimate JointEkf::update(const Sample& s) {
  const auto start = std::chrono::steady_clock::now();
  Interval iv;
  if (auto early = begin(s, start, &iv)) return *early;
  double dt = iv.dt;
  const HeldTorques& torques = iv.torques;
  const bool torque_unknown = iv.torque_unknown;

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
  afterStep(s, res, 1u << joint::kAx);
  if (res.report.gated & (1u << joint::kOmega1Meas)) ++counters_.gated_omega1;
  if (res.report.gated & (1u << joint::kOmega2Meas)) ++counters_.gated_omega2;
  if (res.report.missing) ++counters_.missing;
  const bool gated = res.report.gated || torques.bad;
  if (gated) ++counters_.gated;

  const char* detail = "";
  const EstimateStatus status =
      stepStatus(res, time, hold, torque_unknown ? "torque" : (standstill ? "standstill" : "lock"),
                 gated, res.report.missing || torques.missing, &detail, &counters_);
  return finish(s, status, detail, start);
}

}  // namespace motomu::ekf
