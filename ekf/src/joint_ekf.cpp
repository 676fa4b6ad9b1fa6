/// @file joint_ekf.cpp
/// The joint four-state friction EKF ("ekf"); rules in friction_ekf.hpp / docs/ekf.md.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {

template <int NK, ErrorStates E>
JointEkfT<NK, E>::JointEkfT(const EstimatorModel& model, const EkfOptions& options)
    : Base(model, options, EkfVariant::kJoint),
      model_(FrictionModel(model, options.modelSettings()), options.slip_stiffness.bounds()) {
  if (options.slip_stiffness.count() != NK) {
    throw std::invalid_argument("JointEkfT: slip_stiffness options ask for " +
                                std::to_string(options.slip_stiffness.count()) +
                                " stiffness states, this filter has " + std::to_string(NK));
  }
  if (errorStates(options) != E) {
    throw std::invalid_argument(
        "JointEkfT: the sensor and road error options ask for another layout than this filter's");
  }
  auto& f = this->filter_;
  const EkfOptions& o = this->options_;
  f.q_density.setZero();
  f.q_density.template head<joint::kN>() << o.q_vx, o.q_omega, o.q_omega, o.q_mu;
  constexpr int b = JointModelT<NK, E>::kOffsetIndex;
  for (int i = 0; i < JointModelT<NK, E>::kErrorStates; ++i) {
    const ErrorStateOptions& eo = o.errorOptions(i);
    const bool estimated = eo.mode == AxOffsetMode::kEstimate;
    f.q_density(b + i) = estimated ? eo.q : 0.0;
    f.frozen(b + i) = estimated ? 0.0 : 1.0;
  }
  fixed_ = f.frozen;
  f.r.setZero();
  f.r(joint::kAx, joint::kAx) = o.sigma_ax * o.sigma_ax;
  f.r(joint::kOmega1Meas, joint::kOmega1Meas) = o.sigma_omega1 * o.sigma_omega1;
  f.r(joint::kOmega2Meas, joint::kOmega2Meas) = o.sigma_omega2 * o.sigma_omega2;
  f.plausible << o.ax_limit, o.omega_limit, o.omega_limit;
}

template <int NK, ErrorStates E>
void JointEkfT<NK, E>::initialise(const Sample& s) {
  const EkfOptions& o = this->options_;
  const BikeParameters& bike = this->bike_;
  const double v0 = initialSpeed(s, bike);
  this->initialiseTorques(s);
  typename JointModelT<NK, E>::template StateT<double> x;
  x.template head<joint::kN>() << v0, plausibleOmega(s.omega1) ? s.omega1 : v0 / bike.radius_front,
      plausibleOmega(s.omega2) ? s.omega2 : v0 / bike.radius_rear, o.mu0;
  typename FrictionFilter<JointModelT<NK, E>>::Cov p;
  p.setZero();
  const double sw = o.omega_sigma0 * o.omega_sigma0;
  p.diagonal().template head<joint::kN>() << o.vx_sigma0 * o.vx_sigma0, sw, sw,
      o.mu_sigma0 * o.mu_sigma0;
  const BoundedScale& kb = model_.stiffnessBounds();
  for (int i = 0; i < NK; ++i) {
    // Prior k = 1 with std sigma0: s = s(1), var(s) = (sigma0 / (dk/ds))^2.
    const double s0 = kb.coordinate(1.0);
    const double sd = o.slip_stiffness.sigma0 / kb.slope(s0);
    x(joint::kStiffness + i) = s0;
    p(joint::kStiffness + i, joint::kStiffness + i) = sd * sd;
  }
  constexpr int b = JointModelT<NK, E>::kOffsetIndex;
  for (int i = 0; i < JointModelT<NK, E>::kErrorStates; ++i) {
    const ErrorStateOptions& eo = o.errorOptions(i);
    // A fixed error of the full layout: a consider state with a negligible variance (kept
    // positive so that P stays positive definite).
    const bool estimated = eo.mode == AxOffsetMode::kEstimate;
    const double sd = estimated ? eo.sigma0 : 1e-9;
    // A consider state at its known value (nominal unless setSlowParameters gave one).
    x(b + i) = estimated ? nominalError(i) : model_.knownParameters()(theta::kAxOffset + i);
    p(b + i, b + i) = sd * sd;
  }
  this->startFilter(s, x, p);
}

namespace {
/// The theta entry of SlowParameters entry j.
constexpr int kSlowTheta[SlowParameters::kCount] = {
    theta::kStiffnessFront, theta::kStiffnessRear,    theta::kAxOffset,
    theta::kRadiusScale,    theta::kTorqueScaleFront, theta::kTorqueScaleRear};
}  // namespace

template <int NK, ErrorStates E>
bool JointEkfT<NK, E>::setSlowParameters(const SlowParameters& p) {
  this->checkSlowParameters(p);
  if (NK > 0 &&
      (p.given[SlowParameters::kStiffnessFront] || p.given[SlowParameters::kStiffnessRear])) {
    return false;  // this filter estimates the stiffness itself
  }
  constexpr int b = JointModelT<NK, E>::kOffsetIndex;
  for (int j = SlowParameters::kAxOffset; j < SlowParameters::kCount; ++j) {
    const int i = kSlowTheta[j] - theta::kAxOffset;
    if (p.given[j] && i < JointModelT<NK, E>::kErrorStates && fixed_(b + i) == 0.0) return false;
  }
  ModelParameters<double> known = model_.knownParameters();
  for (int j = 0; j < SlowParameters::kCount; ++j) {
    if (p.given[j]) known(kSlowTheta[j]) = p.value[j];
  }
  model_.setKnownParameters(known);
  // The full layout carries a fixed error as a consider state: it takes the value there.
  if (this->initialised_) {
    auto& f = this->filter_;
    for (int j = SlowParameters::kAxOffset; j < SlowParameters::kCount; ++j) {
      const int i = kSlowTheta[j] - theta::kAxOffset;
      if (p.given[j] && i < JointModelT<NK, E>::kErrorStates) f.ekf.x(b + i) = p.value[j];
    }
    f.markGood();
  }
  return true;
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::stiffness(int i) const {
  if (NK == 0) return 1.0;
  return model_.stiffnessBounds().scale(
      this->filter_.ekf.x(joint::kStiffness + std::min(i, NK - 1)));
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::stiffnessSigma(int i) const {
  if (NK == 0) return 0.0;
  const int j = joint::kStiffness + std::min(i, NK - 1);
  const double var = std::max(this->filter_.ekf.P(j, j), 0.0);
  return model_.stiffnessBounds().slope(this->filter_.ekf.x(j)) * std::sqrt(var);
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::error(int i) const {
  return model_.error(this->filter_.ekf.x, i);
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::errorSigma(int i) const {
  if (i >= JointModelT<NK, E>::kErrorStates) return 0.0;
  const int j = JointModelT<NK, E>::kOffsetIndex + i;
  return std::sqrt(std::max(this->filter_.ekf.P(j, j), 0.0));
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::axOffset() const {
  return error(0);
}

template <int NK, ErrorStates E>
double JointEkfT<NK, E>::axOffsetSigma() const {
  return errorSigma(0);
}

template <int NK, ErrorStates E>
void JointEkfT<NK, E>::wheelSpeeds(Estimate* e) const {
  const auto& x = this->filter_.ekf.x;
  e->vx = x(joint::kVx);
  e->omega1 = x(joint::kOmega1);
  e->omega2 = x(joint::kOmega2);
  e->stiffness_count = NK;
  bool learned = NK > 0;
  for (int i = 0; i < NK; ++i) {
    e->stiffness[i] = stiffness(i);
    e->stiffness_sigma[i] = stiffnessSigma(i);
    learned = learned && e->stiffness_sigma[i] <= this->options_.slip_stiffness.learned_sigma;
  }
  e->stiffness_learned = learned;
  // The estimated errors: those not held as consider states.
  constexpr int b = JointModelT<NK, E>::kOffsetIndex;
  for (int i = 0; i < JointModelT<NK, E>::kErrorStates; ++i) {
    if (fixed_(b + i) == 0.0) e->setEstimatedError(i, error(i), errorSigma(i));
  }
}

template <int NK, ErrorStates E>
Estimate JointEkfT<NK, E>::update(const Sample& s) {
  const auto start = std::chrono::steady_clock::now();
  typename Base::Interval iv;
  if (auto early = this->begin(s, start, &iv)) return *early;
  double dt = iv.dt;
  const HeldTorques& torques = iv.torques;
  const bool torque_unknown = iv.torque_unknown;
  auto& filter_ = this->filter_;
  auto& counters_ = this->counters_;
  const EkfOptions& options_ = this->options_;
  const BikeParameters& bike_ = this->bike_;
  const double v_min_ = this->v_min_;

  TimeStep time = TimeStep::kContinuous;
  if (dt > options_.max_gap) {
    time = TimeStep::kRestarted;
    // No prediction across a long gap (restartAfterGap); the wheel states restart from their
    // measurements, uncorrelated.
    auto& x = filter_.ekf.x;
    auto& p = filter_.ekf.P;
    restartAfterGap(x, p, joint::kVx, joint::kMu, s, bike_, options_, dt, &counters_);
    // The stiffness and the offset keep their values, their random walks over the gap.
    for (int i = joint::kStiffness; i < JointModelT<NK, E>::kStates; ++i) {
      p(i, i) += filter_.q_density(i) * dt;
    }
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
  // Loads from the previous sample's a_x less the estimated offset (the specific force).
  u.op = model_.model().operatingPoint(this->inputs_.ax() - model_.offset(filter_.ekf.x), vx);
  u.substeps = model_.model().substeps(dt, model_.slipRate(u, filter_.ekf.x, vx));
  // The stiffness coordinates' random walk: k's own density q mapped to s (dk/ds floored at
  // 2 % of the range, so the density stays finite close to a bound).
  const BoundedScale& kb = model_.stiffnessBounds();
  for (int i = 0; i < NK; ++i) {
    const double slope =
        std::max(kb.slope(filter_.ekf.x(joint::kStiffness + i)), 0.02 * (kb.max - kb.min));
    filter_.q_density(joint::kStiffness + i) = options_.slip_stiffness.q / (slope * slope);
  }

  const bool standstill = vx < options_.v_hold;
  const bool locked =
      std::abs(measuredSlip(s.omega1, bike_.radius_front, vx, v_min_)) > options_.lock_slip ||
      std::abs(measuredSlip(s.omega2, bike_.radius_rear, vx, v_min_)) > options_.lock_slip;
  const bool hold = standstill || locked || torque_unknown;
  if (hold) ++counters_.hold;

  typename JointModelT<NK, E>::template MeasT<double> y;
  y << s.ax, s.omega1, s.omega2;
  // The stiffness learns in the linear region only (linear_utilisation); nearer the peak the
  // slip carries mu_max, and k is a consider state.
  const double utilisation =
      std::isfinite(s.ax) ? std::abs(s.ax) / (bike_.gravity * std::max(filter_.mu(), 1e-3)) : 1.0;
  const bool freeze_stiffness = NK > 0 && utilisation > options_.slip_stiffness.linear_utilisation;
  const int frozen_from = freeze_stiffness ? static_cast<int>(joint::kStiffness) : 0;
  const int frozen_to = freeze_stiffness ? static_cast<int>(joint::kStiffness) + NK : 0;
  // An error learnt below a utilisation (learn_below) is a consider state above it.
  constexpr int b = JointModelT<NK, E>::kOffsetIndex;
  filter_.frozen = fixed_;
  for (int i = 0; i < JointModelT<NK, E>::kErrorStates; ++i) {
    if (utilisation > options_.errorOptions(i).learn_below) filter_.frozen(b + i) = 1.0;
  }
  const auto res = filter_.step(model_, u, y, hold, frozen_from, frozen_to);
  this->afterStep(s, res, 1u << joint::kAx);
  if (res.report.gated & (1u << joint::kOmega1Meas)) ++counters_.gated_omega1;
  if (res.report.gated & (1u << joint::kOmega2Meas)) ++counters_.gated_omega2;
  if (res.report.missing) ++counters_.missing;
  const bool gated = res.report.gated || torques.bad;
  if (gated) ++counters_.gated;

  const char* detail = "";
  const EstimateStatus status =
      stepStatus(res, time, hold, torque_unknown ? "torque" : (standstill ? "standstill" : "lock"),
                 gated, res.report.missing || torques.missing, &detail, &counters_);
  return this->finish(s, status, detail, start);
}

template class JointEkfT<0, ErrorStates::kNone>;
template class JointEkfT<1, ErrorStates::kNone>;
template class JointEkfT<2, ErrorStates::kNone>;
template class JointEkfT<0, ErrorStates::kAxOffset>;
template class JointEkfT<1, ErrorStates::kAxOffset>;
template class JointEkfT<2, ErrorStates::kAxOffset>;
template class JointEkfT<0, ErrorStates::kAll>;
template class JointEkfT<1, ErrorStates::kAll>;
template class JointEkfT<2, ErrorStates::kAll>;

ErrorStates errorStates(const EstimatorOptions& options) {
  if (options.estimatesErrorsBeyondOffset()) return ErrorStates::kAll;
  return options.estimatesAnyError() ? ErrorStates::kAxOffset : ErrorStates::kNone;
}

namespace {
template <ErrorStates E>
std::unique_ptr<Estimator> makeJoint(const EstimatorModel& model, const EkfOptions& options) {
  switch (options.slip_stiffness.count()) {
    case 1:
      return std::make_unique<JointEkfT<1, E>>(model, options);
    case 2:
      return std::make_unique<JointEkfT<2, E>>(model, options);
    default:
      return std::make_unique<JointEkfT<0, E>>(model, options);
  }
}
}  // namespace

std::unique_ptr<Estimator> makeJointEkf(const EstimatorModel& model, const EkfOptions& options) {
  switch (errorStates(options)) {
    case ErrorStates::kAll:
      return makeJoint<ErrorStates::kAll>(model, options);
    case ErrorStates::kAxOffset:
      return makeJoint<ErrorStates::kAxOffset>(model, options);
    default:
      return makeJoint<ErrorStates::kNone>(model, options);
  }
}

}  // namespace motomu::ekf
