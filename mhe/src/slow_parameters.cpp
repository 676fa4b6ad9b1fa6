/// @file slow_parameters.cpp
/// SlowParameterEstimator: the sample store of the current contiguous segment, the chain of
/// posteriors that gives each window its arrival cost, the window NLP on the MHE's model and
/// the p-marginal of the inverse Gauss-Newton Hessian (formulation in slow_parameters.hpp).

#include "motomu/mhe/slow_parameters.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

#include "motomu/core/covariance.hpp"
#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/window_nlp.hpp"

namespace motomu::mhe {

struct SlowParameterEstimator::Impl {
  virtual ~Impl() = default;
  virtual bool update(const Sample& s, double fast_mu) = 0;
  SlowParameterEstimate latest;
  SlowStatistics stats;
};

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A sanitised sample of the current segment (torques held, implausible measurements NaN).
struct StoredSample {
  double t = 0.0, t1 = 0.0, t2 = 0.0;
  double ax = 0.0, omega1 = 0.0, omega2 = 0.0;
  double fast_mu = std::numeric_limits<double>::quiet_NaN();  ///< the fast estimate, if given
  long index = 0;     ///< running number of the stored samples (identifies nodes across solves)
  bool node = false;  ///< a window node sits at this sample
};

/// The window parameters p = [k_1, k_2, (b, gamma, rho, c_1, c_2), (r_1, r_2)] and
/// SlowParameters entry j (NE: 0 or 5 errors).
template <int NE>
int paramOf(int j) {
  if (j <= SlowParameters::kStiffnessRear) return j;
  if (NE == 0) return -1;
  // b, rho, c_1, c_2 -> errors 0, 2, 3, 4 after the two stiffness scales
  constexpr int kError[SlowParameters::kCount] = {-1, -1, 0, 2, 3, 4};
  return 2 + kError[j];
}

/// An interval of the window with its time relative to the end of the window (tau <= 0, at its
/// middle) and the square root of its measurements' age weight, sqrt(w) = exp(tau / (2
/// forgetting_s)) (1 without forgetting).
struct SlowInterval {
  MheInterval d;
  double tau = 0.0;             ///< s
  double sqrt_weight = 1.0;     ///< scales the whitened measurement residuals
  double mu_sigma_scale = 1.0;  ///< scales S_mu (a change point: mu_change_sigma_scale)
};

/// The window model: the MHE's model (Inner) with, when Trend, the stiffness scales linear in
/// time over the window, k_i(tau) = k_i + r_i tau (p = [inner p; r_1, r_2], k_i the value at the
/// window's end), fed into the shared model as they are; the whitened measurement residuals
/// of an interval scaled by its sqrt_weight (the process terms are not weighted).
template <class Inner, bool Trend>
class WindowModel {
 public:
  static constexpr int kStates = Inner::kStates;
  static constexpr int kInnerParams = Inner::kParams;
  static constexpr int kParams = kInnerParams + (Trend ? 2 : 0);
  static constexpr int kRate = kInnerParams;  ///< r_1 (r_2 next), when Trend
  using Interval = SlowInterval;
  template <class T>
  using VecX = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using VecP = Eigen::Matrix<T, kParams, 1>;

  WindowModel(const EstimatorModel& model, const MotorcycleModelSettings& settings,
              double rate_bound)
      : inner_(model, settings), rate_bound_(rate_bound) {}
  const Inner& inner() const { return inner_; }

  int residualCount(const Interval& d) const { return inner_.residualCount(d.d); }
  template <class T>
  void evaluate(const VecX<T>& x, const VecP<T>& p, const Interval& d, VecX<T>* next,
                T* res) const {
    Eigen::Matrix<T, kInnerParams, 1> q = p.template head<kInnerParams>();
    if constexpr (Trend) {
      q(0) += p(kRate) * T(d.tau);
      q(1) += p(kRate + 1) * T(d.tau);
    }
    inner_.evaluate(x, q, d.d, next, res);
    if (d.sqrt_weight != 1.0) {
      const int n = inner_.residualCount(d.d);
      for (int i = 0; i < n; ++i) res[i] *= T(d.sqrt_weight);
    }
  }
  Eigen::Matrix<double, kStates, 1> processSigma(const Interval& d) const {
    Eigen::Matrix<double, kStates, 1> s = inner_.processSigma(d.d);
    s(Inner::kMuIndex) *= d.mu_sigma_scale;
    return s;
  }
  Eigen::Matrix<double, kStates, 1> stateLower() const { return inner_.stateLower(); }
  Eigen::Matrix<double, kStates, 1> stateUpper() const { return inner_.stateUpper(); }
  Eigen::Matrix<double, kParams, 1> paramLower() const {
    Eigen::Matrix<double, kParams, 1> lo;
    lo.template head<kInnerParams>() = inner_.paramLower();
    if constexpr (Trend) lo.template tail<2>().setConstant(-rate_bound_);
    return lo;
  }
  Eigen::Matrix<double, kParams, 1> paramUpper() const {
    Eigen::Matrix<double, kParams, 1> hi;
    hi.template head<kInnerParams>() = inner_.paramUpper();
    if constexpr (Trend) hi.template tail<2>().setConstant(rate_bound_);
    return hi;
  }

 private:
  Inner inner_;
  double rate_bound_;
};

template <MheErrors E, bool Trend>
class SlowRunner final : public SlowParameterEstimator::Impl {
 public:
  using Inner = MotorcycleMheModel<true, 2, E>;
  using Model = WindowModel<Inner, Trend>;
  using Nlp = WindowNlp<Model>;
  static constexpr int NX = Model::kStates;
  static constexpr int NP = Model::kParams;
  static constexpr int NA = NX + NP;
  static constexpr int NE = Inner::kErrors;
  static constexpr int kMu = Inner::kMuIndex;
  static constexpr int kE = Inner::kErrorParam;
  static constexpr int kRate = Model::kRate;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecP = Eigen::Matrix<double, NP, 1>;
  using VecA = Eigen::Matrix<double, NA, 1>;
  using MatA = Eigen::Matrix<double, NA, NA>;
  using MatP = Eigen::Matrix<double, NP, NP>;

  SlowRunner(const EstimatorModel& model, const SlowParameterOptions& o)
      : o_(o),
        model_(model, modelSettings(o), o.trend_bound),
        solver_(o.ipopt),
        node_period_(1.0 / o.rate) {
    prior_mean_ = VecP::Zero();
    prior_cov_ = MatP::Zero();
    for (int i = 0; i < 2; ++i) {
      prior_mean_(i) = 1.0;
      const double sd = o.slip_stiffness.sigma0;
      pinned_[i] = !o.estimatesStiffness();
      prior_cov_(i, i) = pinned_[i] ? 1.0 : sd * sd;
      q_(i) = pinned_[i] ? 0.0 : o.slip_stiffness.q;
    }
    if constexpr (Trend) {
      for (int i = 0; i < 2; ++i) {  // the rates of k: prior N(0, trend_sigma0^2)
        prior_mean_(kRate + i) = 0.0;
        pinned_[kRate + i] = pinned_[i];
        prior_cov_(kRate + i, kRate + i) = pinned_[i] ? 1.0 : o.trend_sigma0 * o.trend_sigma0;
        q_(kRate + i) = pinned_[i] ? 0.0 : o.trend_q;
      }
    }
    for (int i = 0; i < NE; ++i) {
      const ErrorStateOptions& eo = o.errorOptions(i);
      prior_mean_(kE + i) = nominalError(i);
      pinned_[kE + i] = eo.mode != AxOffsetMode::kEstimate;
      prior_cov_(kE + i, kE + i) = pinned_[kE + i] ? 1.0 : eo.sigma0 * eo.sigma0;
      q_(kE + i) = pinned_[kE + i] ? 0.0 : eo.q;
    }
    p_warm_ = prior_mean_;
    report(prior_mean_, prior_cov_, 0.0, 0.0, false);
    process_delta_ = VecX::Zero();
    process_delta_(kMu) = o.mu_huber_delta;
  }

  bool update(const Sample& in, double fast_mu) override {
    if (!std::isfinite(in.t) || (have_prev_ && !(in.t > prev_t_))) return false;
    const double h = have_prev_ ? in.t - prev_t_ : 0.0;
    const bool gap = have_prev_ && h > o_.max_gap;
    have_prev_ = true;
    prev_t_ = in.t;
    StoredSample s;
    s.t = in.t;
    s.t1 = torque(in.T1, in.t, &last_t1_, &last_t1_time_);
    s.t2 = torque(in.T2, in.t, &last_t2_, &last_t2_time_);
    s.ax = plausible(in.ax, o_.ax_limit);
    s.omega1 = plausible(in.omega1, o_.omega_limit);
    s.omega2 = plausible(in.omega2, o_.omega_limit);
    s.fast_mu = fast_mu;
    // Data the model cannot explain end the segment: an unknown torque or wheel speed (none
    // valid for longer than max_gap: a CAN bus's wheel speeds between its frames are only
    // missing measurements), a bike slower than v_hold, a sample gap. A segment starts at a
    // sample with a wheel speed.
    const double speed = measuredSpeed(s);
    if (std::isfinite(speed)) {
      last_speed_ = speed;
      last_speed_time_ = in.t;
    }
    const bool torque_unknown =
        in.t - last_t1_time_ > o_.max_gap || in.t - last_t2_time_ > o_.max_gap;
    const bool speed_unknown = in.t - last_speed_time_ > o_.max_gap;
    if (torque_unknown || speed_unknown || !(last_speed_ >= std::max(o_.v_hold, 1e-3))) {
      endSegment();
      return false;
    }
    if (gap) endSegment();
    if (samples_.empty() && !std::isfinite(speed)) return false;
    if (samples_.empty()) {
      ++stats.segments;
      segment_start_ = s.t;
      last_node_t_ = -kInf;
      last_solve_t_ = -kInf;
    }
    s.index = next_index_++;
    s.node = samples_.empty() || s.t - last_node_t_ >= node_period_ - 0.5 * h;
    if (s.node) last_node_t_ = s.t;
    samples_.push_back(s);
    trim(s.t);
    if (!s.node) return false;
    if (s.t - last_solve_t_ < o_.period_s - 0.5 * node_period_) return false;
    if (s.t - segment_start_ < o_.min_window_s - 0.5 * node_period_) return false;
    last_solve_t_ = s.t;
    solve(s.t);
    return true;
  }

 private:
  /// A posterior of the chain: the estimate of p from the data up to t_end.
  struct Posterior {
    double t_end = 0.0;
    VecP mean;
    MatP cov;
    VecP center;  ///< s, the time each entry stands for (SlowParameterEstimate::center_t)
  };

  static MotorcycleModelSettings modelSettings(const SlowParameterOptions& o) {
    MotorcycleModelSettings m;
    m.shared = o;
    m.vx_min = o.vx_min;
    return m;
  }

  /// The held torque: a finite value within torque_limit replaces *last (its time *when).
  double torque(double v, double t, double* last, double* when) const {
    if (std::isfinite(v) && std::abs(v) <= o_.torque_limit) {
      *last = v;
      *when = t;
    }
    return *last;
  }
  /// NaN for a missing or implausible (+-Inf, beyond limit) measurement.
  static double plausible(double v, double limit) {
    return std::abs(v) <= limit ? v : std::numeric_limits<double>::quiet_NaN();
  }
  /// Mean of the measured wheel speeds omega_i r_i (m/s); NaN without any.
  double measuredSpeed(const StoredSample& s) const {
    const BikeParameters& b = model_.inner().estimatorModel().bike;
    const double v1 = s.omega1 * b.radius_front, v2 = s.omega2 * b.radius_rear;
    if (!std::isfinite(v1)) return v2;
    if (!std::isfinite(v2)) return v1;
    return 0.5 * (v1 + v2);
  }

  void endSegment() {
    samples_.clear();
    warm_.clear();
  }

  /// Drops the samples no span can reach any more (older than window_s + period_s + 1 s).
  void trim(double now) {
    const double keep = o_.window_s + o_.period_s + 1.0;
    while (samples_.size() > 2 && samples_[1].t < now - keep) samples_.pop_front();
    while (!samples_.empty() && !samples_.front().node) samples_.pop_front();
  }

  /// The arrival cost of a span ending at now: the latest posterior that ended at or before
  /// max(now - window_s, segment start) with the random walk since (that posterior in
  /// *from), else the prior (*from empty). Returns the time its data end (-inf for the prior).
  double arrival(double now, VecP* mean, MatP* cov, std::optional<Posterior>* from) const {
    const double limit = std::max(now - o_.window_s, segment_start_) + 0.25 * node_period_;
    const Posterior* best = nullptr;
    for (const Posterior& p : history_) {
      if (p.t_end <= limit) best = &p;
    }
    from->reset();
    if (best) *from = *best;
    if (!best) {
      *mean = prior_mean_;
      *cov = prior_cov_;
      return -kInf;
    }
    // From the end of its data to now: k_i + r_i dt with the trend, and the random walks,
    //   mean' = Phi mean,   P' = Phi P Phi^T + diag(q) dt,   Phi = [I dt I; 0 I] on (k, r).
    const double dt = now - best->t_end;
    MatP phi = MatP::Identity();
    if constexpr (Trend) {
      phi(0, kRate) = phi(1, kRate + 1) = dt;
    }
    *mean = phi * best->mean;
    *cov = phi * best->cov * phi.transpose();
    for (int i = 0; i < NP; ++i) {
      if (!pinned_[i]) (*cov)(i, i) += q_(i) * dt;
    }
    // With forgetting, the data behind the posterior are at least dt old: their information
    // weighs exp(-dt / forgetting_s) as the window's own samples of that age do.
    if (o_.forgetting_s > 0.0) *cov *= std::exp(dt / o_.forgetting_s);
    for (int i = 0; i < NP; ++i) {
      if (!pinned_[i]) continue;
      cov->row(i).setZero();
      cov->col(i).setZero();
      (*cov)(i, i) = 1.0;
    }
    return best->t_end;
  }

  /// Model samples of [first, last) (positions in samples_): every stride-th sample with the
  /// h-weighted mean torque of the samples it stands for, its own measurements, and loads
  /// from the mean finite a_x of those samples less the offset estimate b.
  SlowInterval interval(std::size_t first, std::size_t last, double vx_guess, const VecP& p,
                        double now) {
    std::vector<MheSample> ms;
    ms.reserve((last - first) / static_cast<std::size_t>(o_.stride) + 1);
    MheInterval d;
    const double b = NE > 0 ? p(kE) : 0.0;
    const FrictionModel& fm = model_.inner().friction();
    for (std::size_t j = first; j < last; j += static_cast<std::size_t>(o_.stride)) {
      const std::size_t end = std::min(j + static_cast<std::size_t>(o_.stride), last);
      MheSample m;
      const StoredSample& s = samples_[j];
      m.h = samples_[end].t - s.t;
      double t1 = 0.0, t2 = 0.0, ax_sum = 0.0;
      int ax_n = 0;
      for (std::size_t i = j; i < end; ++i) {
        const double hi = samples_[i + 1].t - samples_[i].t;
        t1 += hi * samples_[i].t1;
        t2 += hi * samples_[i].t2;
        if (std::isfinite(samples_[i].ax)) ax_sum += samples_[i].ax, ++ax_n;
      }
      m.t1 = t1 / m.h;
      m.t2 = t2 / m.h;
      m.ax = s.ax;
      m.omega1 = s.omega1;
      m.omega2 = s.omega2;
      if (ax_n > 0) last_ax_ = ax_sum / ax_n;
      m.op = fm.operatingPoint(last_ax_ - b, vx_guess);
      m.substeps = fm.substeps(m.h, fm.slipRate(m.op, vx_guess, p(0), p(1)));
      d.residual_count += std::isfinite(m.ax) + std::isfinite(m.omega1) + std::isfinite(m.omega2);
      d.duration += m.h;
      ms.push_back(m);
    }
    d.samples = std::move(ms);
    SlowInterval w;
    w.tau = 0.5 * (samples_[first].t + samples_[last].t) - now;
    if (o_.forgetting_s > 0.0) w.sqrt_weight = std::exp(0.5 * w.tau / o_.forgetting_s);
    if (o_.mu_change_threshold > 0.0 && isChangePoint(last))
      w.mu_sigma_scale = o_.mu_change_sigma_scale;
    w.d = std::move(d);
    return w;
  }

  /// Whether the fast estimate moved by more than mu_change_threshold within the lookback
  /// before sample `last` (a position in samples_; false where either value is unknown).
  bool isChangePoint(std::size_t last) const {
    const StoredSample& end = samples_[last];
    const double from_t = end.t - o_.mu_change_lookback_s;
    auto it = std::lower_bound(samples_.begin(), samples_.end(), from_t,
                               [](const StoredSample& s, double t) { return s.t < t; });
    if (it == samples_.end()) return false;
    const double change = end.fast_mu - it->fast_mu;
    return std::isfinite(change) && std::abs(change) > o_.mu_change_threshold;
  }

  /// The state of the previous solution at the node of sample `index`, if it had one there.
  const VecX* warmNode(long index) const {
    auto it = std::lower_bound(warm_.begin(), warm_.end(), index,
                               [](const std::pair<long, VecX>& a, long i) { return a.first < i; });
    return it != warm_.end() && it->first == index ? &it->second : nullptr;
  }

  /// The warm start of a node the previous solution did not have (the data since its last
  /// node): v_x from the previous node by the measured specific force less the offset,
  ///   v_x,k+1 = v_x,k + sum_j (a_x,j - b) h_j   (the model's dv_x/dt where a_x is missing),
  /// the wheel speeds as measured at the node (else the model's prediction), mu_max held but
  /// at least the interval's peak utilisation max_j |a_x,j - b| / g (the tyres cannot give
  /// more; after an upward friction step the old mu_max would leave k to explain the larger
  /// forces). An open-loop prediction of the model drifts from the data within seconds (and
  /// then costs Ipopt iterations); this start stays next to them.
  VecX newNode(const VecX& prev, std::size_t first, std::size_t last, const VecP& p,
               const SlowInterval& d, std::vector<double>* scratch) const {
    scratch->resize(static_cast<std::size_t>(model_.residualCount(d)));
    VecX next;
    model_.evaluate(prev, p, d, &next, scratch->data());
    if (!next.allFinite()) next = prev;
    const double b = NE > 0 ? p(kE) : 0.0;
    double vx = prev(kVx), peak = 0.0;
    bool measured = true;
    for (std::size_t j = first; j < last; ++j) {
      if (!std::isfinite(samples_[j].ax)) {
        measured = false;
        continue;
      }
      vx += (samples_[j].ax - b) * (samples_[j + 1].t - samples_[j].t);
      peak = std::max(peak, std::abs(samples_[j].ax - b));
    }
    if (measured) next(kVx) = vx;
    const StoredSample& s = samples_[last];
    if (std::isfinite(s.omega1)) next(kOmega1) = s.omega1;
    if (std::isfinite(s.omega2)) next(kOmega2) = s.omega2;
    next(kMu) = std::max(prev(kMu), peak / model_.inner().estimatorModel().bike.gravity);
    return clampState(next);
  }

  VecX clampState(const VecX& x) const {
    return x.cwiseMax(model_.stateLower()).cwiseMin(model_.stateUpper());
  }

  void solve(double now) {
    const auto start = Clock::now();
    VecP a;
    MatP pa;
    std::optional<Posterior> from;
    const double t_a = arrival(now, &a, &pa, &from);
    const double span_start = std::max({t_a, segment_start_, now - o_.window_s - o_.period_s});
    // The nodes of the span.
    std::vector<std::size_t> nodes;
    for (std::size_t j = 0; j < samples_.size(); ++j) {
      if (samples_[j].node && samples_[j].t >= span_start - 0.25 * node_period_) nodes.push_back(j);
    }
    if (nodes.size() < 2) return;
    const int n_int = static_cast<int>(nodes.size()) - 1;
    // p starts from the previous solution (inside the bounds; pinned entries at their value).
    VecP lo = model_.paramLower(), hi = model_.paramUpper();
    VecP p0 = p_warm_.cwiseMax(lo).cwiseMin(hi);
    for (int i = 0; i < NP; ++i) {
      if (pinned_[i]) lo(i) = hi(i) = p0(i) = std::clamp(prior_mean_(i), lo(i), hi(i));
    }
    // Node 0: the previous solution there, else the wheel speeds with mu0.
    std::vector<VecX> x(nodes.size());
    if (const VecX* w = warmNode(samples_[nodes[0]].index)) {
      x[0] = *w;
    } else {
      x[0] = fromMeasurement(samples_[nodes[0]]);
    }
    intervals_.clear();
    intervals_.reserve(static_cast<std::size_t>(n_int));
    std::vector<double> scratch;
    last_ax_ = std::isfinite(samples_[nodes[0]].ax) ? samples_[nodes[0]].ax : 0.0;
    for (int k = 0; k < n_int; ++k) {
      intervals_.push_back(interval(nodes[k], nodes[k + 1], x[k](kVx), p0, now));
      const VecX* w = warmNode(samples_[nodes[k + 1]].index);
      if (w) {
        x[k + 1] = *w;
      } else {
        x[k + 1] = newNode(x[k], nodes[k], nodes[k + 1], p0, intervals_.back(), &scratch);
      }
    }
    Eigen::VectorXd z0((n_int + 1) * NX + NP);
    for (int k = 0; k <= n_int; ++k) z0.template segment<NX>(k * NX) = x[k];
    z0.template tail<NP>() = p0;
    // Arrival cost: a broad prior on node 0 (v_x, omega, mu_max are nuisances) and the chain's
    // (a, P_a) on p.
    VecA mean;
    mean.template head<NX>() = x[0];
    mean.template tail<NP>() = a;
    MatA cov = MatA::Zero();
    cov.diagonal().template head<NX>() << o_.vx_sigma0 * o_.vx_sigma0,
        o_.omega_sigma0 * o_.omega_sigma0, o_.omega_sigma0 * o_.omega_sigma0,
        o_.mu_sigma0 * o_.mu_sigma0;
    cov.template bottomRightCorner<NP, NP>() = 0.5 * (pa + pa.transpose());
    for (int i = 0; i < NP; ++i) {
      if (!pinned_[i]) continue;
      cov.row(NX + i).setZero();
      cov.col(NX + i).setZero();
      cov(NX + i, NX + i) = 1.0;
      mean(NX + i) = p0(i);
    }
    Eigen::LLT<MatA> llt(cov);
    ++stats.solves;
    if (llt.info() != Eigen::Success) {
      ++stats.failures;
      stats.last_status = "arrival covariance not positive definite";
      return;
    }
    const MatA weight = llt.matrixL().solve(MatA::Identity());
    std::vector<const SlowInterval*> ptrs;
    ptrs.reserve(intervals_.size());
    for (const SlowInterval& d : intervals_) ptrs.push_back(&d);
    if (!pattern_ || pattern_intervals_ != n_int) {
      pattern_ = std::make_unique<HessianPattern>(HessianPattern::window(NX, NP, n_int));
      pattern_intervals_ = n_int;
    }
    Nlp nlp(model_, ptrs, mean, weight, RobustLoss{o_.huber_delta}, HessianMode::kGaussNewton,
            pattern_.get());
    nlp.setProcessLoss(process_delta_);
    nlp.setProcessLossCurvature(o_.mu_huber_newton);
    nlp.setParameterBounds(lo, hi);
    nlp.setStart(z0);
    const SolveResult r = solver_.solve(nlp);
    stats.iterations += r.iterations;
    stats.solve_us += r.wall_us;
    stats.eval_us += nlp.evaluationMicroseconds();
    stats.last_status = r.status_text;
    stats.last_nodes = n_int + 1;
    const bool finite =
        static_cast<Eigen::Index>(r.x.size()) == z0.size() &&
        std::all_of(r.x.begin(), r.x.end(), [](double v) { return std::isfinite(v); });
    if (r.status != SolveStatus::kSolved) {
      // No posterior; the last iterate (if finite) is the next warm start, so that the next
      // solve does not start again from data it has already moved away from.
      ++stats.failures;
      if (finite) storeWarmStart(Eigen::Map<const Eigen::VectorXd>(r.x.data(), z0.size()), nodes);
      stats.total_us += microsecondsSince(start);
      return;
    }
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(r.x.data(), z0.size());
    MatP p_cov;
    if (!marginalCovariance(&nlp, z, &p_cov)) {
      ++stats.covariance_failures;
      stats.total_us += microsecondsSince(start);
      return;
    }
    // The solution: the next warm start and a posterior of the chain.
    storeWarmStart(z, nodes);
    const Drift drift = driftOf(p_warm_, p_cov, a, pa, from, 0.5 * (samples_[nodes[0]].t + now));
    history_.push_back({now, p_warm_, p_cov, drift.center});
    // Keep the latest posterior that a later span can still start from, and everything after.
    const double next_limit = now + o_.period_s - o_.window_s;
    while (history_.size() > 1 && history_[1].t_end <= next_limit) history_.pop_front();
    report(p_warm_, p_cov, now, now - samples_[nodes[0]].t, true, &drift);
    stats.total_us += microsecondsSince(start);
  }

  /// The time each entry of a solve stands for and its drift since the chain's predecessor.
  struct Drift {
    VecP center = VecP::Zero();
    VecP rate = VecP::Zero();
    VecP rate_sigma = VecP::Zero();
    bool given[NP] = {};
  };

  /// Drift of the solution p (posterior cov) whose arrival cost was N(a, pa) from the
  /// posterior `from` (empty: the configured prior), its window's data centred at t_w
  /// (equations at SlowParameterEstimate::center_t and ::rate; diagonal entries).
  Drift driftOf(const VecP& p, const MatP& cov, const VecP& a, const MatP& pa,
                const std::optional<Posterior>& from, double t_w) const {
    Drift d;
    d.center.setConstant(t_w);
    for (int i = 0; i < NP; ++i) {
      if (pinned_[i] || !(cov(i, i) > 0.0) || !(pa(i, i) > 0.0)) continue;
      const double info_a = 1.0 / pa(i, i);
      const double info_w = 1.0 / cov(i, i) - info_a;
      if (!(info_w > 1e-9 * info_a)) continue;  // the window taught nothing about entry i
      if (!from) continue;                      // the configured prior stands for no time
      const double t_p = from->center(i);
      d.center(i) = (info_w * t_w + info_a * t_p) / (info_w + info_a);
      const double dt = t_w - t_p;
      if (!(dt > 0.0)) continue;
      const double theta_w = (p(i) / cov(i, i) - a(i) * info_a) / info_w;
      d.rate(i) = (theta_w - from->mean(i)) / dt;
      d.rate_sigma(i) = std::sqrt(1.0 / info_w + std::max(from->cov(i, i), 0.0)) / dt;
      d.given[i] = std::isfinite(d.rate(i)) && std::isfinite(d.rate_sigma(i));
      if (!d.given[i]) d.rate(i) = d.rate_sigma(i) = 0.0;
    }
    return d;
  }

  /// The nodes and parameters of z as the next solve's starting point.
  void storeWarmStart(const Eigen::VectorXd& z, const std::vector<std::size_t>& nodes) {
    warm_.clear();
    for (std::size_t k = 0; k < nodes.size(); ++k)
      warm_.emplace_back(samples_[nodes[k]].index,
                         z.template segment<NX>(static_cast<Eigen::Index>(k) * NX));
    p_warm_ = z.template tail<NP>();
  }

  static double microsecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  }

  VecX fromMeasurement(const StoredSample& s) const {
    const BikeParameters& b = model_.inner().estimatorModel().bike;
    const double w1 =
        std::isfinite(s.omega1) ? s.omega1 : s.omega2 * b.radius_rear / b.radius_front;
    const double w2 =
        std::isfinite(s.omega2) ? s.omega2 : s.omega1 * b.radius_front / b.radius_rear;
    VecX x;
    x << std::max(0.5 * (w1 * b.radius_front + w2 * b.radius_rear), o_.vx_min), std::max(w1, 0.0),
        std::max(w2, 0.0), std::clamp(o_.mu0, o_.mu_lower, o_.mu_upper);
    return x;
  }

  /// The p-marginal of the inverse Gauss-Newton Hessian at z: H X = E_p by a sparse Cholesky
  /// factorisation of the banded Hessian (pinned parameters known: their rows and columns
  /// decoupled, their covariance zero). False when H is not positive definite.
  bool marginalCovariance(Nlp* nlp, const Eigen::VectorXd& z, MatP* p_cov) {
    if (!nlp->linearizeAt(z)) return false;
    nlp->setProcessLossCurvature(false);  // the positive definite IRLS weights
    const int n = nlp->numVariables();
    const int nnz = nlp->numHessianNonzeros();
    std::vector<int> rows(static_cast<std::size_t>(nnz)), cols(static_cast<std::size_t>(nnz));
    std::vector<double> values(static_cast<std::size_t>(nnz));
    nlp->hessian(nullptr, false, 1.0, nullptr, rows.data(), cols.data(), nullptr);
    if (!nlp->hessian(z.data(), false, 1.0, nullptr, nullptr, nullptr, values.data())) return false;
    auto pinnedVar = [&](int v) {
      const int i = v - nlp->paramIndex(0);
      return i >= 0 && pinned_[i];
    };
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(values.size() + NP);
    for (int e = 0; e < nnz; ++e) {
      const std::size_t u = static_cast<std::size_t>(e);
      if (pinnedVar(rows[u]) || pinnedVar(cols[u])) continue;
      triplets.emplace_back(rows[u], cols[u], values[u]);
    }
    for (int i = 0; i < NP; ++i) {
      if (pinned_[i]) triplets.emplace_back(nlp->paramIndex(i), nlp->paramIndex(i), 1.0);
    }
    Eigen::SparseMatrix<double> h(n, n);
    h.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt(h);
    if (llt.info() != Eigen::Success) return false;
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, NP);
    for (int i = 0; i < NP; ++i) e(nlp->paramIndex(i), i) = 1.0;
    const Eigen::MatrixXd sol = llt.solve(e);
    if (llt.info() != Eigen::Success || !sol.allFinite()) return false;
    MatP c = sol.template bottomRows<NP>();
    symmetrize(c);
    for (int i = 0; i < NP; ++i) {
      if (!pinned_[i]) continue;
      c.row(i).setZero();
      c.col(i).setZero();
    }
    *p_cov = c;
    return true;
  }

  /// latest: the estimated entries of p with their covariance.
  void report(const VecP& p, const MatP& cov, double t, double span, bool available,
              const Drift* drift = nullptr) {
    SlowParameterEstimate& e = latest;
    e = SlowParameterEstimate{};
    e.available = available;
    e.t = t;
    e.span_s = span;
    for (int j = 0; j < SlowParameters::kCount; ++j) e.center_t[j] = t;
    for (int j = 0; j < SlowParameters::kCount; ++j) {
      const int i = paramOf<NE>(j);
      if (i < 0 || pinned_[i]) continue;
      e.parameters.set(j, p(i));
      e.sigma[j] = std::sqrt(std::max(cov(i, i), 0.0));
      if (drift) {
        e.center_t[j] = drift->center(i);
        e.rate_given[j] = drift->given[i];
        e.rate[j] = drift->rate(i);
        e.rate_sigma[j] = drift->rate_sigma(i);
      }
      for (int l = 0; l < SlowParameters::kCount; ++l) {
        const int m = paramOf<NE>(l);
        if (m < 0 || pinned_[m]) continue;
        e.covariance[j * SlowParameters::kCount + l] = cov(i, m);
      }
    }
    if constexpr (Trend) {
      for (int i = 0; i < 2; ++i) {
        if (pinned_[i]) continue;
        e.trend_given[i] = true;
        e.trend[i] = p(kRate + i);
        e.trend_sigma[i] = std::sqrt(std::max(cov(kRate + i, kRate + i), 0.0));
        e.trend_covariance[i] = cov(i, kRate + i);
      }
    }
  }

  SlowParameterOptions o_;
  Model model_;
  IpoptSolver solver_;
  double node_period_;
  VecX process_delta_;
  VecP prior_mean_, q_ = VecP::Zero(), p_warm_;
  MatP prior_cov_;
  bool pinned_[NP] = {};
  std::deque<StoredSample> samples_;
  std::deque<Posterior> history_;
  std::vector<std::pair<long, VecX>> warm_;  ///< previous solution, by node sample index
  std::vector<SlowInterval> intervals_;
  std::unique_ptr<HessianPattern> pattern_;
  int pattern_intervals_ = -1;
  long next_index_ = 0;
  bool have_prev_ = false;
  double prev_t_ = 0.0, segment_start_ = 0.0, last_node_t_ = -kInf, last_solve_t_ = -kInf;
  double last_ax_ = 0.0;
  double last_t1_ = 0.0, last_t2_ = 0.0, last_t1_time_ = -kInf, last_t2_time_ = -kInf;
  double last_speed_ = 0.0, last_speed_time_ = -kInf;  ///< latest measured wheel speed (m/s)
};

template <MheErrors E, bool Trend>
std::unique_ptr<SlowParameterEstimator::Impl> makeRunner(const EstimatorModel& model,
                                                         const SlowParameterOptions& o) {
  return std::make_unique<SlowRunner<E, Trend>>(model, o);
}

}  // namespace

SlowParameterEstimator::SlowParameterEstimator(const EstimatorModel& model,
                                               const SlowParameterOptions& options)
    : options_(options) {
  options_.validate();
  bool errors = false;
  for (int i = 0; i < theta::kErrorCount; ++i) errors = errors || options_.estimatesError(i);
  const bool trend = options_.stiffness_trend && options_.estimatesStiffness();
  if (errors) {
    impl_ = trend ? makeRunner<MheErrors::kAll, true>(model, options_)
                  : makeRunner<MheErrors::kAll, false>(model, options_);
  } else {
    impl_ = trend ? makeRunner<MheErrors::kNone, true>(model, options_)
                  : makeRunner<MheErrors::kNone, false>(model, options_);
  }
}

SlowParameterEstimator::~SlowParameterEstimator() = default;

bool SlowParameterEstimator::update(const Sample& sample) {
  return impl_->update(sample, std::numeric_limits<double>::quiet_NaN());
}

bool SlowParameterEstimator::update(const Sample& sample, double fast_mu) {
  return impl_->update(sample, fast_mu);
}

const SlowParameterEstimate& SlowParameterEstimator::latest() const { return impl_->latest; }

const SlowStatistics& SlowParameterEstimator::statistics() const { return impl_->stats; }

}  // namespace motomu::mhe
