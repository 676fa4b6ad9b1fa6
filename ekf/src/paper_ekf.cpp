/// @file paper_ekf.cpp
/// The switching EKF of Klinger et al. ("ekf-paper"); rules in friction_ekf.hpp / docs/ekf.md.
#include <algorithm>
#include <cmath>
#include <limits>

#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {

PaperEkf::PaperEkf(const EstimatorModel& model, const EkfOptions& options)
    : FrictionEkfBase(model, options, EkfVariant::kSwitching),
      front_(FrictionModel(model, options.modelSettings()), Wheel::kFront,
             options.free_wheel_inertia),
      rear_(FrictionModel(model, options.modelSettings()), Wheel::kRear,
            options.free_wheel_inertia) {
  filter_.q_density << options_.q_vx, options_.q_omega, options_.q_mu;
  filter_.r.setZero();
  filter_.r(wheel::kAx, wheel::kAx) = options_.sigma_ax * options_.sigma_ax;
  filter_.r(wheel::kOmegaMeas, wheel::kOmegaMeas) = options_.sigma_omega2 * options_.sigma_omega2;
  filter_.plausible << options_.ax_limit, options_.omega_limit;
}

void PaperEkf::initialise(const Sample& s) {
  const double v0 = initialSpeed(s, bike_);
  initialiseTorques(s);
  mode_ = Mode::kCoast;
  mode_ = selectMode(t1_, t2_);
  active_ = mode_ == Mode::kBrake ? Wheel::kFront : Wheel::kRear;
  const SingleWheelModel& m = model(active_);
  const double w = active_ == Wheel::kFront ? s.omega1 : s.omega2;
  const double w_other = active_ == Wheel::kFront ? s.omega2 : s.omega1;
  const double r_other = active_ == Wheel::kFront ? bike_.radius_rear : bike_.radius_front;
  omega_other_ = plausibleOmega(w_other) ? w_other : v0 / r_other;
  SingleWheelModel::StateT<double> x;
  x << v0, plausibleOmega(w) ? w : v0 / m.radius(), options_.mu0;
  Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
  p.diagonal() << options_.vx_sigma0 * options_.vx_sigma0,
      options_.omega_sigma0 * options_.omega_sigma0, options_.mu_sigma0 * options_.mu_sigma0;
  const double sw = active_ == Wheel::kFront ? options_.sigma_omega1 : options_.sigma_omega2;
  filter_.r(wheel::kOmegaMeas, wheel::kOmegaMeas) = sw * sw;
  startFilter(s, x, p);
}

PaperEkf::Mode PaperEkf::selectMode(double t1, double t2) const {
  const double a1 = std::abs(t1), a2 = std::abs(t2);
  if (mode_ == Mode::kDrive && a2 > options_.torque_off) return Mode::kDrive;
  if (mode_ == Mode::kBrake && a1 > options_.torque_off) return Mode::kBrake;
  const bool on1 = a1 > options_.torque_on, on2 = a2 > options_.torque_on;
  if (on1 && on2) return a2 >= a1 ? Mode::kDrive : Mode::kBrake;
  if (on2) return Mode::kDrive;
  if (on1) return Mode::kBrake;
  return Mode::kCoast;
}

void PaperEkf::handOver(Wheel to, const Sample& s) {
  auto& x = filter_.ekf.x;
  auto& p = filter_.ekf.P;
  const double r = to == Wheel::kFront ? bike_.radius_front : bike_.radius_rear;
  const double sw = to == Wheel::kFront ? options_.sigma_omega1 : options_.sigma_omega2;
  const double w = to == Wheel::kFront ? s.omega1 : s.omega2;
  // The wheel that becomes inactive is displayed from its measurement from now on.
  omega_other_ = x(wheel::kOmega);
  // Keep the (v_x, mu_max) block with its cross covariance; the new omega is uncorrelated.
  if (plausibleOmega(w)) {
    reinitialiseState(x, p, wheel::kOmega, w, sw * sw);
  } else {
    reinitialiseState(
        x, p, wheel::kOmega, x(wheel::kVx) / r,
        p(wheel::kVx, wheel::kVx) / (r * r) + options_.omega_sigma0 * options_.omega_sigma0);
  }
  filter_.r(wheel::kOmegaMeas, wheel::kOmegaMeas) = sw * sw;
  filter_.markGood();
  filter_.resetGateHistory();
  switch_time_ = s.t;
  active_ = to;
  ++counters_.switches;
}

void PaperEkf::wheelSpeeds(Estimate* e) const {
  e->vx = filter_.ekf.x(wheel::kVx);
  const double w_active = filter_.ekf.x(wheel::kOmega);
  e->omega1 = active_ == Wheel::kFront ? w_active : omega_other_;
  e->omega2 = active_ == Wheel::kFront ? omega_other_ : w_active;
}

Estimate PaperEkf::update(const Sample& s) {
  const auto start = std::chrono::steady_clock::now();
  Interval iv;
  if (auto early = begin(s, start, &iv)) return *early;
  double dt = iv.dt;
  const HeldTorques& torques = iv.torques;
  const bool torque_unknown = iv.torque_unknown;

  // Structure selection and hand-over.
  const Mode mode = selectMode(torques.t1, torques.t2);
  const Wheel want =
      mode == Mode::kDrive ? Wheel::kRear : (mode == Mode::kBrake ? Wheel::kFront : active_);
  if (want != active_) handOver(want, s);
  mode_ = mode;
  const SingleWheelModel& m = model(active_);
  const double w_meas = active_ == Wheel::kFront ? s.omega1 : s.omega2;
  const double w_other = active_ == Wheel::kFront ? s.omega2 : s.omega1;
  // The inactive wheel's speed is only displayed; an absurd value is still reported.
  const bool other_absurd = !std::isnan(w_other) && !(std::abs(w_other) <= options_.omega_limit);
  if (std::isfinite(w_other) && !other_absurd) omega_other_ = w_other;
  if (other_absurd) {
    ++(active_ == Wheel::kFront ? counters_.gated_omega2 : counters_.gated_omega1);
  }

  // A long gap: no prediction across it (restartAfterGap); the wheel state restarts from its
  // measurement, uncorrelated.
  TimeStep time = TimeStep::kContinuous;
  if (dt > options_.max_gap) {
    time = TimeStep::kRestarted;
    auto& x = filter_.ekf.x;
    auto& p = filter_.ekf.P;
    restartAfterGap(x, p, wheel::kVx, wheel::kMu, s, bike_, options_, dt, &counters_);
    if (plausibleOmega(w_meas)) {
      reinitialiseState(x, p, wheel::kOmega, w_meas,
                        filter_.r(wheel::kOmegaMeas, wheel::kOmegaMeas));
    }
    dt = 0.0;
  }

  ModelInput u;
  u.dt = dt;
  u.torques.front = active_ == Wheel::kFront ? torques.t1 : 0.0;
  u.torques.rear = active_ == Wheel::kRear ? torques.t2 : 0.0;
  const double vx = filter_.ekf.x(wheel::kVx);
  u.op = m.model().operatingPoint(inputs_.ax(), vx);
  u.substeps = m.model().substeps(dt, m.slipRate(u, vx));

  // Hold mu_max: standstill, locked/spinning wheel, or coasting (no structure excited).
  const bool standstill = vx < options_.v_hold;
  const bool locked = std::abs(measuredSlip(w_meas, m.radius(), vx, v_min_)) > options_.lock_slip;
  const bool settling = s.t - switch_time_ < options_.switch_hold;
  const bool hold = standstill || locked || settling || torque_unknown || mode == Mode::kCoast;
  if (hold) ++counters_.hold;

  SingleWheelModel::MeasT<double> y;
  y(wheel::kAx) = settling ? std::numeric_limits<double>::quiet_NaN() : s.ax;
  y(wheel::kOmegaMeas) = w_meas;
  const auto res = filter_.step(m, u, y, hold);
  const unsigned ax_bit = 1u << wheel::kAx, w_bit = 1u << wheel::kOmegaMeas;
  afterStep(s, res, ax_bit);
  if (res.report.gated & w_bit) {
    ++(active_ == Wheel::kFront ? counters_.gated_omega1 : counters_.gated_omega2);
  }
  const unsigned missing = res.report.missing & ~(settling ? ax_bit : 0u);  // not the dropped a_x
  if (missing) ++counters_.missing;

  const bool gated = res.report.gated || torques.bad || other_absurd;
  if (gated) ++counters_.gated;

  const char* detail = "";
  const EstimateStatus status = stepStatus(
      res, time, hold,
      torque_unknown
          ? "torque"
          : (standstill ? "standstill" : (locked ? "lock" : (settling ? "switch" : "coast"))),
      gated, missing || torques.missing, &detail, &counters_);
  return finish(s, status, detail, start);
}

}  // namespace motomu::ekf
