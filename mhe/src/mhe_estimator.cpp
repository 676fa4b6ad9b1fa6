/// @file mhe_estimator.cpp
/// MheEstimator: sample bookkeeping around MovingHorizon<MotorcycleMheModel<...>>.
///
/// Timeline: the first sample defines node 0 (prior from its wheel speeds). Sample j's
/// measurements and torques enter when sample j+1 arrives (then h_j = t_{j+1} - t_j is known).
/// When a sample arrives at least 1/rate after the last node it becomes the next node: the
/// interval is closed, the window solved, and the estimate is the last node, i.e. the state at
/// this sample's time. Every other update propagates the last estimate by one RK4 sample step.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/moving_horizon.hpp"

namespace motomu::mhe {

struct MheEstimator::Impl {
  virtual ~Impl() = default;
  virtual Estimate update(const Sample& s) = 0;
  virtual void inform(double prior_mean, double prior_sigma) = 0;
  virtual bool setSlowParameters(const SlowParameters& p) = 0;
  MheStatistics stats;
};

namespace {

MotorcycleModelSettings modelSettings(const MheOptions& o) {
  MotorcycleModelSettings m;
  m.shared = o;
  m.vx_min = o.vx_min;
  return m;
}

template <bool RW, int NK, MheErrors E>
class Runner : public MheEstimator::Impl {
 public:
  using Model = MotorcycleMheModel<RW, NK, E>;
  using Horizon = MovingHorizon<Model>;
  static constexpr int NX = Model::kStates;
  static constexpr int NA = Horizon::NA;
  static constexpr int kMu = 3;                      ///< index of mu in [x; p]
  static constexpr int kK = Model::kStiffnessParam;  ///< first k in p
  static constexpr int kE = Model::kErrorParam;      ///< first sensor / road error in p
  static constexpr int NE = Model::kErrors;

  Runner(const EstimatorModel& model, const MheOptions& o)
      : o_(o), model_(model, modelSettings(o)), node_period_(1.0 / o.rate) {
    hopt_.horizon = o.horizon;
    hopt_.arrival = o.arrival;
    hopt_.arrival_mean = o.arrival_mean;
    hopt_.loss.delta = o.huber_delta;
    hopt_.hessian = o.hessian;
    hopt_.warm_start_duals = o.warm_start_duals;
    hopt_.ipopt = o.ipopt;
    hopt_.ipopt.warm_start_init_point = o.warm_start_duals;
    hopt_.solver = o.solver;
    hopt_.ceres = o.ceres;
    hopt_.ceres.budget_ms = o.ipopt.budget_ms;
    mu_ = o.mu0;
    mu_var_ = o.mu_sigma0 * o.mu_sigma0;
    for (int i = 0; i < NK; ++i) {
      k_[i] = 1.0;
      k_var_[i] = o.slip_stiffness.sigma0 * o.slip_stiffness.sigma0;
    }
    for (int i = 0; i < NE; ++i) {
      e_[i] = nominalError(i);
      const double sd = model_.errorOptions(i).sigma0;
      e_var_[i] = sd * sd;
    }
  }

  Estimate update(const Sample& in) override {
    bool gated = false, missing = false;
    const Sample s = sanitize(in, &gated, &missing);
    const EstimateStatus base = gated     ? EstimateStatus::kGated
                                : missing ? EstimateStatus::kMissing
                                          : EstimateStatus::kOk;
    if (!std::isfinite(in.t)) {
      return estimate(last_t_, EstimateStatus::kMissing, "sample time not finite: ignored");
    }
    last_t_ = in.t;
    if (!started_) {
      if (!hasWheelSpeed(s)) return estimate(in.t, EstimateStatus::kMissing, "no wheel speed");
      startOrHold(s, mu_var_);
      return estimate(in.t, base, "");
    }
    const double h = s.t - prev_.t;
    if (!(h > 0.0)) {
      return estimate(in.t, EstimateStatus::kMissing, "sample time not increasing: ignored");
    }
    if (h > o_.max_gap) {
      if (!hasWheelSpeed(s)) {
        return estimate(in.t, EstimateStatus::kMissing, "sample gap, no wheel speed");
      }
      ++stats.restarts;
      startOrHold(s, std::min(mu_var_ + o_.q_mu * h, o_.mu_sigma0 * o_.mu_sigma0));
      return estimate(in.t, base == EstimateStatus::kOk ? EstimateStatus::kMissing : base,
                      "sample gap: window restarted");
    }
    // A torque held longer than max_gap is an unknown input: without it the window cannot
    // tell mu_max, so it is stopped and mu_max held, its variance growing by its random walk
    // (status hold "torque missing"); the window restarts when both torques are valid again.
    if (s.t - last_t1_time_ > o_.max_gap || s.t - last_t2_time_ > o_.max_gap) {
      if (horizon_) enterHold(s.t);
      prev_ = s;
      if (hasWheelSpeed(s)) setFromMeasurement(s);
      mu_var_ = heldVariance(s.t);
      return estimate(in.t, EstimateStatus::kHold, "torque missing");
    }
    if (!horizon_) {  // held below v_hold: follow the wheel speeds, keep mu_max
      prev_ = s;
      if (hasWheelSpeed(s) && measuredSpeed(s) >= o_.v_hold) {
        startOrHold(s, heldVariance(s.t));
      } else if (hasWheelSpeed(s)) {
        setFromMeasurement(s);
      }
      return estimate(in.t, base, "");
    }
    // Sample prev_ is complete now (its interval h is known).
    MheSample m;
    m.h = h;
    m.t1 = prev_.T1, m.t2 = prev_.T2;
    m.ax = prev_.ax, m.omega1 = prev_.omega1, m.omega2 = prev_.omega2;
    pending_.push_back(m);
    if (std::isfinite(prev_.ax)) last_ax_ = prev_.ax;
    propagate(m);
    prev_ = s;

    EstimateStatus status = base;
    std::string detail;
    int iterations = 0;
    if (s.t - t_node_ >= node_period_ - 0.5 * h) {
      if constexpr (NK > 0) freezeStiffnessOutsideLinearRegion();
      MheInterval d = model_.makeInterval(std::move(pending_), state_(kVx), last_ax_, kFront(),
                                          kRear(), offset());
      pending_.clear();
      t_node_ = s.t;
      const HorizonStep step = horizon_->push(d);
      ++stats.solves;
      stats.iterations += step.iterations;
      stats.solve_us += step.solve_us;
      stats.eval_us += step.eval_us;
      if (step.arrival_fallback) ++stats.arrival_fallbacks;
      iterations = step.iterations;
      if (step.status != SolveStatus::kSolved) {
        status = step.status == SolveStatus::kTimeout ? EstimateStatus::kTimeout
                                                      : EstimateStatus::kFailed;
        detail = step.status_text;
        if (step.status == SolveStatus::kNonFinite) detail += " (non-finite solution)";
        (step.status == SolveStatus::kTimeout ? stats.timeouts : stats.failures)++;
      }
      // Solved: the last node. Otherwise the previous solution propagated by the model (the
      // horizon keeps it as its trajectory and warm start).
      setFromNode();
      if constexpr (RW) {
        if (o_.jump_threshold > 0.0 && step.status == SolveStatus::kSolved &&
            ++solves_since_jump_test_ >= o_.jump_period) {
          solves_since_jump_test_ = 0;
          if (jumpTest()) detail = "downward jump of mu_max";
        }
      }
      // Too slow to tell anything about mu_max: hold it. The same test (measured wheel
      // speed) as for the restart, so the two cannot alternate.
      if (o_.v_hold > 0.0 && hasWheelSpeed(s) && measuredSpeed(s) < o_.v_hold) enterHold(s.t);
    }
    Estimate e = estimate(in.t, status, detail);
    e.iterations = iterations;
    return e;
  }

  /// The prior replaces mu_max and its variance; a running window restarts at the last sample
  /// with it as the arrival cost of mu_max (v_x, omega from the current estimate, their prior
  /// sigmas as at a start): the samples before the information belong to the previous road.
  void inform(double prior_mean, double prior_sigma) override {
    mu_ = std::clamp(prior_mean, o_.mu_lower, o_.mu_upper);
    mu_var_ = prior_sigma * prior_sigma;
    if (horizon_) start(prev_, mu_var_);
  }

  bool setSlowParameters(const SlowParameters& p) override {
    using S = SlowParameters;
    if (NK > 0 && (p.given[S::kStiffnessFront] || p.given[S::kStiffnessRear])) return false;
    // The errors of SlowParameters from b on, as indices of theta's errors (b, gamma, rho, c).
    constexpr int kError[S::kCount] = {-1, -1, 0, 2, 3, 4};
    for (int j = S::kAxOffset; j < S::kCount; ++j) {
      if (p.given[j] && NE > 0 && model_.errorOptions(kError[j]).mode == AxOffsetMode::kEstimate)
        return false;  // estimated by this MHE
    }
    if constexpr (NK == 0) {
      if (p.given[S::kStiffnessFront]) k_[0] = p.value[S::kStiffnessFront];
      if (p.given[S::kStiffnessRear]) k_[1] = p.value[S::kStiffnessRear];
    }
    for (int j = S::kAxOffset; j < S::kCount; ++j) {
      if (p.given[j]) e_[kError[j]] = p.value[j];
    }
    ModelParameters<double> known = modelParameters<double>(1.0, k_[0], k_[1]);
    for (int i = 0; i < theta::kErrorCount; ++i) known(theta::kAxOffset + i) = e_[i];
    model_.setKnownTheta(known);
    if (horizon_) horizon_->model().setKnownTheta(known);
    return true;
  }

 private:
  /// Plausibility gate. NaN measurements are missing; +-Inf, |a_x| > ax_limit and |omega_i| >
  /// omega_limit are gated (both enter the model as "not measured"). A NaN torque is missing,
  /// an infinite one or |T| > torque_limit gated; either way the last valid torque is held.
  Sample sanitize(const Sample& in, bool* gated, bool* missing) {
    Sample s = in;
    auto torque = [&](double v, double* last) {
      if (std::isfinite(v) && std::abs(v) <= o_.torque_limit) {
        *last = v;
      } else {
        (std::isnan(v) ? *missing : *gated) = true;
      }
      return *last;
    };
    s.T1 = torque(in.T1, &last_t1_);
    s.T2 = torque(in.T2, &last_t2_);
    if (std::isfinite(in.t)) {
      if (s.T1 == in.T1) last_t1_time_ = in.t;
      if (s.T2 == in.T2) last_t2_time_ = in.t;
    }
    auto meas = [&](double v, double limit) {
      if (std::isnan(v)) {
        *missing = true;
        return v;
      }
      if (!(std::abs(v) <= limit)) {
        *gated = true;
        return std::numeric_limits<double>::quiet_NaN();
      }
      return v;
    };
    s.ax = meas(in.ax, o_.ax_limit);
    s.omega1 = meas(in.omega1, o_.omega_limit);
    s.omega2 = meas(in.omega2, o_.omega_limit);
    return s;
  }

  /// Stops the window at time t and holds mu_max from here.
  void enterHold(double t) {
    horizon_.reset();
    hold_since_ = t;
    hold_var_ = mu_var_;
  }
  /// The variance of the held mu_max at time t: its random walk since the hold began, capped
  /// at the prior's (or the held variance, if larger; it never shrinks while held),
  ///   var = min(var_hold + q_mu (t - t_hold), max(mu_sigma0^2, var_hold)).
  double heldVariance(double t) const {
    const double cap = std::max(o_.mu_sigma0 * o_.mu_sigma0, hold_var_);
    return std::min(hold_var_ + o_.q_mu * (t - hold_since_), cap);
  }

  static bool hasWheelSpeed(const Sample& s) {
    return std::isfinite(s.omega1) || std::isfinite(s.omega2);
  }
  /// Mean of the measured wheel speeds omega_i r_i (m/s).
  double measuredSpeed(const Sample& s) const {
    const BikeParameters& b = model_.estimatorModel().bike;
    const double v1 = s.omega1 * b.radius_front, v2 = s.omega2 * b.radius_rear;
    if (!std::isfinite(v1)) return v2;
    if (!std::isfinite(v2)) return v1;
    return 0.5 * (v1 + v2);
  }
  /// States from the wheel speeds (a missing one from the other at zero slip).
  void setFromMeasurement(const Sample& s) {
    const BikeParameters& b = model_.estimatorModel().bike;
    const double w1 =
        std::isfinite(s.omega1) ? s.omega1 : s.omega2 * b.radius_rear / b.radius_front;
    const double w2 =
        std::isfinite(s.omega2) ? s.omega2 : s.omega1 * b.radius_front / b.radius_rear;
    state_(kVx) = std::max(0.5 * (w1 * b.radius_front + w2 * b.radius_rear), o_.vx_min);
    state_(kOmega1) = std::max(w1, 0.0);
    state_(kOmega2) = std::max(w2, 0.0);
  }

  /// (Re)starts the window at sample s, or holds when the bike is slower than v_hold.
  void startOrHold(const Sample& s, double mu_var) {
    started_ = true;
    mu_var_ = mu_var;
    prev_ = s;
    setFromMeasurement(s);
    if (o_.v_hold > 0.0 && measuredSpeed(s) < o_.v_hold) {
      enterHold(s.t);
      return;
    }
    start(s, mu_var);
  }

  /// A new window with node 0 at sample s: prior from the wheel speeds and mu_max.
  void start(const Sample& s, double mu_var) {
    typename Horizon::VecX x0;
    x0.template head<3>() = state_;
    typename Horizon::VecP p0;
    if constexpr (RW) {
      x0(kMu) = mu_;
    } else {
      p0(0) = mu_;
    }
    typename Horizon::MatA p_init = Horizon::MatA::Zero(), p_fixed = Horizon::MatA::Zero();
    p_init.diagonal().template head<4>() << o_.vx_sigma0 * o_.vx_sigma0,
        o_.omega_sigma0 * o_.omega_sigma0, o_.omega_sigma0 * o_.omega_sigma0, mu_var;
    p_fixed.diagonal().template head<4>() << o_.fixed_vx_sigma * o_.fixed_vx_sigma,
        o_.fixed_omega_sigma * o_.fixed_omega_sigma, o_.fixed_omega_sigma * o_.fixed_omega_sigma,
        o_.fixed_mu_sigma * o_.fixed_mu_sigma;
    // The stiffness scales keep what earlier windows learned (mean and variance).
    for (int i = 0; i < NK; ++i) {
      p0(kK + i) = k_[i];
      p_init(NX + kK + i, NX + kK + i) = k_var_[i];
      p_fixed(NX + kK + i, NX + kK + i) = o_.slip_stiffness.sigma0 * o_.slip_stiffness.sigma0;
    }
    // The sensor and road errors too; a fixed one is a known constant at its nominal value.
    for (int i = 0; i < NE; ++i) {
      const double sd = model_.errorOptions(i).sigma0;
      p0(kE + i) = e_[i];
      p_init(NX + kE + i, NX + kE + i) = e_var_[i];
      p_fixed(NX + kE + i, NX + kE + i) = sd * sd;
    }
    horizon_ = std::make_unique<Horizon>(model_, hopt_, x0, p0, p_init, p_fixed);
    if (RW && o_.jump_threshold > 0.0 && o_.jump_solver != o_.solver)
      horizon_->setAlternativeSolver(makeNlpSolver(o_.jump_solver, o_.ipopt, o_.ceres));
    if constexpr (NE > 0) horizon_->setKnownParameters(model_.knownParameters());
    pending_.clear();
    utilisation_.clear();
    utilisation_next_ = 0;
    stats.jump_evidence = 0.0;  // the jump test starts afresh with the window
    solves_since_jump_test_ = 0;
    t_node_ = s.t;
    if (std::isfinite(s.ax)) last_ax_ = s.ax;
  }

  /// The stiffness learns in the linear region only, as in the joint EKF: the window fits k
  /// when the measured utilisation |a_x| / (g mu_max) of every sample in it (and in the
  /// interval leaving it) is at most linear_utilisation; otherwise k is a consider parameter
  /// of this window (MovingHorizon::freezeParameters). A missing a_x counts as beyond it.
  void freezeStiffnessOutsideLinearRegion() {
    const double g_mu = model_.estimatorModel().bike.gravity * std::max(mu_, 1e-3);
    double peak = 0.0;
    for (const MheSample& m : pending_)
      peak = std::max(peak, std::isfinite(m.ax) ? std::abs(m.ax) / g_mu : 1.0);
    // Ring buffer of the last horizon + 1 intervals (sized once, no per-step allocation).
    if (utilisation_.empty()) utilisation_.reserve(static_cast<std::size_t>(o_.horizon) + 1);
    if (utilisation_.size() < static_cast<std::size_t>(o_.horizon) + 1) {
      utilisation_.push_back(peak);
    } else {
      utilisation_[utilisation_next_] = peak;
    }
    utilisation_next_ = (utilisation_next_ + 1) % (static_cast<std::size_t>(o_.horizon) + 1);
    const bool linear = *std::max_element(utilisation_.begin(), utilisation_.end()) <=
                        o_.slip_stiffness.linear_utilisation;
    horizon_->freezeParameters(linear ? 0 : kK, linear ? 0 : kK + NK);
  }

  /// One sample step of the reported estimate (RK4 with the sample's torques).
  void propagate(const MheSample& m) {
    MheInterval d = model_.makeInterval({m}, state_(kVx), last_ax_, kFront(), kRear(), offset());
    typename Horizon::VecX x, next;
    x.template head<3>() = state_;
    typename Horizon::VecP p;
    if constexpr (RW) {
      x(kMu) = mu_;
    } else {
      p(0) = mu_;
    }
    for (int i = 0; i < NK; ++i) p(kK + i) = k_[i];
    for (int i = 0; i < NE; ++i) p(kE + i) = e_[i];
    double res[3];
    model_.evaluate(x, p, d, &next, res);
    if (next.allFinite()) {
      state_ = next.template head<3>().cwiseMax(model_.stateLower().template head<3>());
    }
  }

  void setFromNode() {
    const typename Horizon::VecX& x = horizon_->lastNode();
    state_ = x.template head<3>();
    if constexpr (RW) {
      mu_ = x(kMu);
    } else {
      mu_ = horizon_->params()(0);
    }
    const double var = horizon_->lastCovariance()(kMu, kMu);
    if (std::isfinite(var) && var >= 0.0) mu_var_ = var;
    for (int i = 0; i < NK; ++i) {
      k_[i] = horizon_->params()(kK + i);
      const double kv = horizon_->lastCovariance()(NX + kK + i, NX + kK + i);
      if (std::isfinite(kv) && kv >= 0.0) k_var_[i] = kv;
    }
    for (int i = 0; i < NE; ++i) {
      e_[i] = horizon_->params()(kE + i);
      const double ev = horizon_->lastCovariance()(NX + kE + i, NX + kE + i);
      if (std::isfinite(ev) && ev >= 0.0) e_var_[i] = ev;
    }
  }

  /// The downward jump test of mu_max (MheOptions::jump_threshold) on the window just solved;
  /// true when it found a jump (the belief about mu_max replaced, the window restarted).
  bool jumpTest() {
    const double mu_hat = horizon_->lastNode()(kMu);
    const double j0 = horizon_->lastObjective();
    const double start_mu = std::max(MheOptions::kJumpStartRatio * mu_hat, o_.mu_lower);
    if (!std::isfinite(j0) || start_mu >= MheOptions::kJumpRatio * mu_hat) return false;
    ++stats.jump_tests;
    const typename Horizon::Alternative alt = horizon_->solveUninformed(kMu, start_mu);
    const double mu_1 = alt.status == SolveStatus::kSolved ? alt.last(kMu) : mu_hat;
    if (!std::isfinite(alt.objective) || !(mu_1 <= MheOptions::kJumpRatio * mu_hat)) {
      stats.jump_evidence = 0.0;  // no lower road in this window
      return false;
    }
    const double ratio = std::max(0.0, j0 - alt.objective);
    if (o_.jump_accumulate) {
      // The share of the window's intervals that are new since the last test, so that
      // overlapping windows do not count the same data twice.
      const double share = std::min(1.0, static_cast<double>(o_.jump_period) / o_.horizon);
      stats.jump_evidence =
          std::max(0.0, stats.jump_evidence + share * ratio - MheOptions::kJumpDrift);
    } else {
      stats.jump_evidence = ratio;
    }
    if (!(stats.jump_evidence > o_.jump_threshold)) return false;
    ++stats.jumps;
    stats.jump_evidence = 0.0;
    inform(mu_1, o_.mu_sigma0);
    return true;
  }

  /// The estimate of the accelerometer offset b (its known value when not estimated: 0
  /// unless setSlowParameters gave one).
  double offset() const { return e_[0]; }

  /// The stiffness scales (estimated, or known: 1 unless setSlowParameters gave them).
  double kFront() const { return k_[0]; }
  double kRear() const { return NK == 1 ? k_[0] : k_[1]; }

  Estimate estimate(double t, EstimateStatus status, const std::string& detail) const {
    Estimate e;
    e.t = t;
    e.mu_max = mu_;
    e.mu_sigma = std::sqrt(mu_var_);
    e.vx = state_(kVx);
    e.omega1 = state_(kOmega1);
    e.omega2 = state_(kOmega2);
    e.status = status;
    if (status == EstimateStatus::kOk && !horizon_) e.status = EstimateStatus::kHold;
    e.detail = detail;
    e.stiffness_count = NK;
    bool learned = NK > 0;
    for (int i = 0; i < NK; ++i) {
      e.stiffness[i] = k_[i];
      e.stiffness_sigma[i] = std::sqrt(k_var_[i]);
      learned = learned && e.stiffness_sigma[i] <= o_.slip_stiffness.learned_sigma;
    }
    e.stiffness_learned = learned;
    for (int i = 0; i < NE; ++i) {
      if (model_.errorOptions(i).mode == AxOffsetMode::kEstimate) {
        e.setEstimatedError(i, e_[i], std::sqrt(std::max(e_var_[i], 0.0)));
      }
    }
    return e;
  }

  MheOptions o_;
  Model model_;
  HorizonOptions hopt_;
  double node_period_;
  std::unique_ptr<Horizon> horizon_;
  std::vector<MheSample> pending_;
  /// Peak |a_x| / (g mu_max) of the last horizon + 1 intervals (ring buffer, next slot).
  std::vector<double> utilisation_;
  std::size_t utilisation_next_ = 0;
  Sample prev_;
  double t_node_ = 0.0;
  double last_t_ = 0.0;      ///< last finite sample time (echoed for a NaN time)
  double hold_since_ = 0.0;  ///< time the hold below v_hold began
  bool started_ = false;     ///< a first sample with a wheel speed was seen
  double last_ax_ = 0.0, last_t1_ = 0.0, last_t2_ = 0.0;
  double hold_var_ = 0.16;  ///< variance of mu_max when the current hold began
  /// Times of the last valid T_1, T_2 (never: -inf).
  double last_t1_time_ = -std::numeric_limits<double>::infinity();
  double last_t2_time_ = -std::numeric_limits<double>::infinity();
  PlantState<double> state_ = PlantState<double>::Zero();
  double mu_ = 1.0, mu_var_ = 0.16;
  int solves_since_jump_test_ = 0;  ///< MheOptions::jump_period
  double k_[2] = {1.0, 1.0};        ///< stiffness scales (NK of them used)
  double k_var_[2] = {0.0, 0.0};    ///< their variances
  double e_[theta::kErrorCount] = {0.0, 0.0, 1.0, 1.0, 1.0};  ///< sensor and road errors
  double e_var_[theta::kErrorCount] = {};                     ///< their variances
};

template <bool RW, MheErrors E>
std::unique_ptr<MheEstimator::Impl> makeRunner(const EstimatorModel& model, const MheOptions& o) {
  switch (o.slip_stiffness.count()) {
    case 1:
      return std::make_unique<Runner<RW, 1, E>>(model, o);
    case 2:
      return std::make_unique<Runner<RW, 2, E>>(model, o);
    default:
      return std::make_unique<Runner<RW, 0, E>>(model, o);
  }
}

template <bool RW>
std::unique_ptr<MheEstimator::Impl> makeRunner(const EstimatorModel& model, const MheOptions& o) {
  return o.estimatesAnyError() ? makeRunner<RW, MheErrors::kAll>(model, o)
                               : makeRunner<RW, MheErrors::kNone>(model, o);
}

}  // namespace

MheEstimator::MheEstimator(const EstimatorModel& model, const MheOptions& options)
    : options_(options) {
  options_.validate();
  if (options_.mu_model == MuModel::kRandomWalk) {
    impl_ = makeRunner<true>(model, options_);
  } else {
    impl_ = makeRunner<false>(model, options_);
  }
}

MheEstimator::~MheEstimator() = default;

Estimate MheEstimator::update(const Sample& sample) {
  const auto t0 = std::chrono::steady_clock::now();
  Estimate e = impl_->update(sample);
  e.update_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

void MheEstimator::inform(double t, double prior_mean, double prior_sigma) {
  checkPrior(t, prior_mean, prior_sigma);
  impl_->inform(prior_mean, prior_sigma);
}

bool MheEstimator::setSlowParameters(const SlowParameters& p) {
  checkSlowParameters(p);
  return impl_->setSlowParameters(p);
}

const MheStatistics& MheEstimator::statistics() const { return impl_->stats; }

}  // namespace motomu::mhe
