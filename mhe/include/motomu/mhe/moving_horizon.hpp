#pragma once
/// @file moving_horizon.hpp
/// The moving window, generic in the model: intervals in, shifted warm starts, arrival cost
/// updates, solves through the NlpSolver interface (Ipopt by default) and the fall-back on
/// failure. The motorcycle estimator (mhe.hpp) and the linear-Gaussian oracle test both run
/// this class.
///
/// Arrival cost on the first window node z_0 = [x_0; p]:  1/2 |z_0 - a|^2_{P^-1}. When the
/// window is full and a new interval arrives, the oldest interval 0 leaves and (a, P) move to
/// node 1 by one EKF step over interval 0, linearised at the current estimate z_0* (H = de/dz,
/// A = dF/dz, W the IRLS weights of the residuals, Q_0 = diag(S_0^2, sigma_p^2)):
///   P+ = (P^-1 + H^T W H)^-1,            P' = Phi P+ Phi^T + Q_0,   Phi = [A; 0 I]
///   filtered mean:  z+ = z_0* + P+ (P^-1 (a - z_0*) - H^T psi(e(z_0*))),  a' = [F(z+); p+]
///   smoothed mean:  a' = [x_1*; p*]   (the current estimate of the new first node)
/// (Rao, Rawlings & Lee, Automatica 37, 2001, "filtering" and "smoothing" updates.) For a
/// linear-Gaussian model the filtered update makes the MHE equal to the Kalman filter for any
/// N, the smoothed one for N = 1. If the update fails (LLT not positive definite, non-finite)
/// P' = P_fixed and the smoothed mean are used instead, and the fall-back is counted.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "motomu/mhe/modes.hpp"
#include "motomu/mhe/nlp.hpp"
#include "motomu/mhe/window_nlp.hpp"

namespace motomu::mhe {

struct HorizonOptions {
  int horizon = 20;                         ///< N, intervals in a full window
  ArrivalMode arrival = ArrivalMode::kEkf;  ///< covariance update, or always P_fixed
  ArrivalMean arrival_mean = ArrivalMean::kFiltered;
  RobustLoss loss;  ///< Huber on the measurement residuals
  HessianMode hessian = HessianMode::kGaussNewton;
  bool warm_start_duals = false;           ///< pass the shifted bound multipliers to Ipopt
  NlpBackend solver = NlpBackend::kIpopt;  ///< the default solver of every window
  IpoptOptions ipopt;                      ///< of solver kIpopt
  CeresOptions ceres;                      ///< of solver kCeres
};

/// Outcome of one window solve.
struct HorizonStep {
  SolveStatus status = SolveStatus::kFailed;
  std::string status_text;
  int iterations = 0;
  double solve_us = 0.0;
  double eval_us = 0.0;           ///< part of solve_us spent in the NLP's evaluations (model, AD)
  bool arrival_fallback = false;  ///< this step's arrival update fell back to P_fixed
};

template <class Model>
class MovingHorizon {
 public:
  static constexpr int NX = Model::kStates;
  static constexpr int NP = Model::kParams;
  static constexpr int NA = NX + NP;
  using Interval = typename Model::Interval;
  using Nlp = WindowNlp<Model>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecP = Eigen::Matrix<double, NP, 1>;
  using VecA = Eigen::Matrix<double, NA, 1>;
  using MatA = Eigen::Matrix<double, NA, NA>;

  /// The first window node starts with the prior (x0, p0) with covariance P0; P_fixed is the
  /// arrival covariance of the fixed mode and of the fall-back.
  /// `solver` (default: makeNlpSolver(options.solver, options.ipopt, options.ceres)) solves
  /// every window.
  MovingHorizon(const Model& model, const HorizonOptions& options, const VecX& x0, const VecP& p0,
                const MatA& p_initial, const MatA& p_fixed,
                std::unique_ptr<NlpSolver> solver = nullptr)
      : model_(model),
        options_(options),
        solver_(solver ? std::move(solver)
                       : makeNlpSolver(options.solver, options.ipopt, options.ceres)),
        p_fixed_(p_fixed) {
    if (options_.horizon < 1) throw std::invalid_argument("horizon must be >= 1");
    nodes_.push_back(x0);
    p_ = p0;
    arrival_mean_ = stack(x0, p0);
    arrival_cov_ = options_.arrival == ArrivalMode::kFixed ? p_fixed : p_initial;
    if (!factor(arrival_cov_, &arrival_weight_) || !factor(p_fixed_, &fixed_weight_))
      throw std::invalid_argument("arrival covariances must be symmetric positive definite");
    if (options_.arrival == ArrivalMode::kFixed) arrival_weight_ = fixed_weight_;
  }

  /// Adds one interval (shifting the window when full) and solves. On failure the trajectory
  /// stays the prediction of the previous one.
  HorizonStep push(const Interval& d) {
    HorizonStep step;
    // Predict the new node from the last one: the warm start of the new node. Ceres starts
    // exactly there (no interior push), so its one AD pass of the new interval is done here
    // and serves both the prediction and the solver's first linearisation (seeded in solve()).
    VecX next;
    new_block_ok_ = false;
    if (options_.solver == NlpBackend::kCeres) {
      Nlp::linearise(model_, d, nodes_.back(), p_, &new_block_, &ad_scratch_);
      next = new_block_.next;
      new_block_ok_ = true;
    } else {
      std::vector<double> scratch(model_.residualCount(d));
      model_.evaluate(nodes_.back(), p_, d, &next, scratch.data());
    }
    if (!next.allFinite()) next = nodes_.back();
    nodes_.push_back(clampState(next));
    intervals_.push_back(d);
    if (zl_.size() > 0) {  // duals of the new node: copy of the last node's
      zl_.push_back(zl_.back());
      zu_.push_back(zu_.back());
    }
    if (static_cast<int>(intervals_.size()) > options_.horizon) {
      step.arrival_fallback = !shiftArrival();
      if (step.arrival_fallback) ++arrival_fallbacks_;
      intervals_.pop_front();
      nodes_.pop_front();
      if (!prev_blocks_.empty()) prev_blocks_.pop_front();
      if (zl_.size() > 0) {
        zl_.pop_front();
        zu_.pop_front();
      }
    }
    solve(&step);
    return step;
  }

  /// Freezes the window parameters p_i, from <= i < to, for the following pushes (until called
  /// again; [0, 0) freezes none): a consider parameter. Each solve keeps p_i at its arrival
  /// mean a_i (NLP bounds lo = hi = a_i), and the arrival and last-node covariance updates
  /// treat it as known (its Jacobian columns zero, the other variables' covariance conditioned
  /// on it, cross-covariances zero), so no measurement moves it and its variance grows by its
  /// random walk alone:
  ///   a_i+ = a_i,   P_ii+ = P_ii + sigma_i^2(d),   P_ij+ = 0 (j != i).
  /// @throws std::invalid_argument unless 0 <= from <= to <= NP.
  void freezeParameters(int from, int to) {
    if (from < 0 || from > to || to > NP)
      throw std::invalid_argument("freezeParameters: need 0 <= from <= to <= NP");
    frozen_from_ = from, frozen_to_ = to;
  }
  /// Parameters p_i with known[i] true are known constants for every push (as a frozen
  /// parameter: held at the arrival mean, treated as known in the covariance updates; a model
  /// gives them no random walk), on top of those freezeParameters freezes.
  void setKnownParameters(const std::array<bool, static_cast<std::size_t>(NP)>& known) {
    known_ = known;
    any_known_ = std::find(known_.begin(), known_.end(), true) != known_.end();
  }
  bool anyFrozen() const { return frozen_to_ > frozen_from_ || any_known_; }
  /// p_i is frozen for this push (freezeParameters) or known (setKnownParameters).
  bool frozen(int i) const {
    return (i >= frozen_from_ && i < frozen_to_) || known_[static_cast<std::size_t>(i)];
  }

  /// Outcome of solveUninformed().
  struct Alternative {
    SolveStatus status = SolveStatus::kFailed;
    double objective = 0.0;  ///< its window cost J_1
    VecX last;               ///< its last node
  };
  /// The current window re-solved with no arrival information about state component i (its
  /// arrival variance inflated by kUninformedVariance, so the arrival cost of the other
  /// components is their marginal), started from the current trajectory with component i of
  /// every node at `start`. The horizon is not changed. With J_0 = lastObjective(), the
  /// generalised likelihood ratio of "the prior on component i is wrong" is J_0 - J_1 >= 0
  /// (for a linear-Gaussian model 1/2 chi^2 with one degree of freedom under the prior).
  /// @throws std::invalid_argument unless 0 <= i < NX.
  Alternative solveUninformed(int i, double start) {
    if (i < 0 || i >= NX) throw std::invalid_argument("solveUninformed: no such state");
    Alternative alt;
    MatA cov = arrival_cov_, weight;
    cov(i, i) += kUninformedVariance;
    if (!factor(cov, &weight)) return alt;
    std::unique_ptr<Nlp> nlp = makeNlp(weight);
    Eigen::VectorXd z0 = trajectory();
    for (std::size_t k = 0; k < nodes_.size(); ++k)
      z0(static_cast<Eigen::Index>(k) * NX + i) = start;
    nlp->setStart(z0);
    if (options_.warm_start_duals) setCentralMultipliers(nlp.get(), z0);
    const SolveResult r = (alternative_solver_ ? alternative_solver_ : solver_)->solve(*nlp);
    alt.status = r.status;
    alt.objective = r.objective;
    if (r.status == SolveStatus::kSolved)
      alt.last = Eigen::Map<const VecX>(r.x.data() + (nodes_.size() - 1) * NX);
    return alt;
  }
  /// The solver of solveUninformed() (default: the window's own).
  void setAlternativeSolver(std::unique_ptr<NlpSolver> solver) {
    alternative_solver_ = std::move(solver);
  }
  /// Arrival variance added to a component solveUninformed() takes as unknown.
  static constexpr double kUninformedVariance = 1e6;
  /// The window cost J_0 of the last solve (NaN when it did not succeed).
  double lastObjective() const { return last_objective_; }

  const VecX& lastNode() const { return nodes_.back(); }
  const VecP& params() const { return p_; }
  const std::deque<VecX>& nodes() const { return nodes_; }
  int intervals() const { return static_cast<int>(intervals_.size()); }
  int arrivalFallbacks() const { return arrival_fallbacks_; }
  const MatA& arrivalCovariance() const { return arrival_cov_; }
  const VecA& arrivalMean() const { return arrival_mean_; }
  /// Covariance of [x_N; p] at the last node: the arrival covariance carried along the whole
  /// window by the EKF recursion at the current trajectory (equals the smoothing marginal of
  /// the last node for a linear-Gaussian model). Valid after push().
  const MatA& lastCovariance() const { return last_cov_; }
  const Model& model() const { return model_; }
  Model& model() { return model_; }
  const HorizonOptions& options() const { return options_; }

 private:
  static VecA stack(const VecX& x, const VecP& p) {
    VecA a;
    a.template head<NX>() = x;
    if constexpr (NP > 0) a.template tail<NP>() = p;
    return a;
  }
  /// W with W^T W = P^-1: W = L^-1 for P = L L^T.
  static bool factor(const MatA& p, MatA* w) {
    if (!p.allFinite()) return false;
    Eigen::LLT<MatA> llt(0.5 * (p + p.transpose()));
    if (llt.info() != Eigen::Success) return false;
    *w = llt.matrixL().solve(MatA::Identity());
    return w->allFinite();
  }
  VecX clampState(const VecX& x) const {
    return x.cwiseMax(model_.stateLower()).cwiseMin(model_.stateUpper());
  }
  VecP clampParams(const VecP& p) const {
    return p.cwiseMax(model_.paramLower()).cwiseMin(model_.paramUpper());
  }

  const HessianPattern& pattern(int n_int) {
    auto it = patterns_.find(n_int);
    if (it == patterns_.end())
      it = patterns_.emplace(n_int, HessianPattern::window(NX, NP, n_int)).first;
    return it->second;
  }

  std::unique_ptr<Nlp> makeNlp() { return makeNlp(arrival_weight_); }
  /// The window NLP with arrival weight W (W^T W the arrival information).
  std::unique_ptr<Nlp> makeNlp(const MatA& weight) {
    std::vector<const Interval*> ptrs;
    for (const Interval& d : intervals_) ptrs.push_back(&d);
    auto nlp = std::make_unique<Nlp>(model_, ptrs, arrival_mean_, weight, options_.loss,
                                     options_.hessian, &pattern(static_cast<int>(ptrs.size())));
    if constexpr (NP > 0) {
      if (anyFrozen()) {
        VecP lo = model_.paramLower(), hi = model_.paramUpper();
        for (int i = 0; i < NP; ++i) {
          if (frozen(i)) lo(i) = hi(i) = p_(i);
        }
        nlp->setParameterBounds(lo, hi);
      }
    }
    return nlp;
  }
  /// The frozen parameters at their arrival mean (inside the model's bounds).
  void pinFrozen() {
    if constexpr (NP > 0) {
      const VecP a = clampParams(arrival_mean_.template tail<NP>());
      for (int i = 0; i < NP; ++i) {
        if (frozen(i)) p_(i) = a(i);
      }
    }
  }
  /// Block b and covariance p with the frozen parameters treated as known (freezeParameters):
  /// their Jacobian columns zero, the rest of P conditioned on them (as the window cost with
  /// the parameter pinned at its arrival mean does), P_rr - P_rf P_ff^-1 P_fr, and their cross
  /// covariances zero.
  /// The block and covariance an update uses: b and p themselves when nothing is frozen, else
  /// copies in *b_known, *p_known with the frozen parameters treated as known.
  std::pair<const typename Nlp::Block*, const MatA*> asKnown(const typename Nlp::Block& b,
                                                             const MatA& p,
                                                             typename Nlp::Block* b_known,
                                                             MatA* p_known) const {
    if (!anyFrozen()) return {&b, &p};
    *b_known = b;
    *p_known = p;
    treatFrozenAsKnown(b_known, p_known);
    return {b_known, p_known};
  }
  void treatFrozenAsKnown(typename Nlp::Block* b, MatA* p) const {
    for (int i = NX; i < NX + NP; ++i) {
      if (!frozen(i - NX)) continue;
      b->jac.col(i).setZero();
      b->a.col(i).setZero();
      const double v = (*p)(i, i);
      if (v > 0.0) {  // conditioning on p_i (one scalar Schur step)
        const VecA c = p->col(i);
        *p -= c * c.transpose() / v;
      }
      p->row(i).setZero();
      p->col(i).setZero();
      (*p)(i, i) = v;
    }
  }

  Eigen::VectorXd trajectory() const {
    const int n_nodes = static_cast<int>(nodes_.size());
    Eigen::VectorXd z(n_nodes * NX + NP);
    for (int k = 0; k < n_nodes; ++k) z.template segment<NX>(k * NX) = nodes_[k];
    if constexpr (NP > 0) z.template tail<NP>() = p_;
    return z;
  }
  void setTrajectory(const Eigen::VectorXd& z) {
    for (std::size_t k = 0; k < nodes_.size(); ++k)
      nodes_[k] = z.template segment<NX>(static_cast<Eigen::Index>(k) * NX);
    if constexpr (NP > 0) p_ = z.template tail<NP>();
  }

  void solve(HorizonStep* step) {
    pinFrozen();
    std::unique_ptr<Nlp> nlp = makeNlp();
    const Eigen::VectorXd z0 = trajectory();
    nlp->setStart(z0);
    // The previous linearisations of the intervals still in the window (shifted with it).
    for (std::size_t k = 0; k < prev_blocks_.size(); ++k)
      nlp->seedBlock(static_cast<int>(k), prev_blocks_[k]);
    if (new_block_ok_) nlp->seedBlock(nlp->numIntervals() - 1, new_block_);
    if (options_.warm_start_duals && zl_.size() != nodes_.size()) {
      setCentralMultipliers(nlp.get(), z0);  // no duals yet (first solve, after a failure)
    } else if (options_.warm_start_duals) {
      Eigen::VectorXd zl(z0.size()), zu(z0.size());
      for (std::size_t k = 0; k < nodes_.size(); ++k) {
        zl.template segment<NX>(static_cast<Eigen::Index>(k) * NX) = zl_[k];
        zu.template segment<NX>(static_cast<Eigen::Index>(k) * NX) = zu_[k];
      }
      if constexpr (NP > 0) {
        zl.template tail<NP>() = zl_p_;
        zu.template tail<NP>() = zu_p_;
      }
      nlp->setStartMultipliers(zl, zu);
    }
    const SolveResult r = solver_->solve(*nlp);
    last_objective_ =
        r.status == SolveStatus::kSolved ? r.objective : std::numeric_limits<double>::quiet_NaN();
    step->status = r.status;
    step->status_text = r.status_text;
    step->iterations = r.iterations;
    step->solve_us = r.wall_us;
    step->eval_us = nlp->evaluationMicroseconds();
    if (r.status == SolveStatus::kSolved) {
      const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(r.x.data(), z0.size());
      setTrajectory(z);
      storeDuals(r);
    }
    // Linearisation of the current trajectory (solution, or the prediction after a failure):
    // the arrival update of the next shift and the last-node covariance.
    const Eigen::VectorXd z = trajectory();
    lin_ok_ = nlp->linearizeAt(z);
    prev_blocks_.clear();
    if (lin_ok_) {
      lin_block0_ = nlp->block(0);
      for (int k = 0; k < nlp->numIntervals(); ++k) prev_blocks_.push_back(nlp->block(k));
      propagateCovariance(*nlp);
    } else {
      last_cov_ = arrival_cov_;
    }
    lin_z0_ = stack(nodes_[0], p_);
    lin_x1_ = nodes_[1];
  }

  /// Start multipliers on the barrier's central path, z s = mu_init, at the start z0.
  void setCentralMultipliers(Nlp* nlp, const Eigen::VectorXd& z0) const {
    Eigen::VectorXd lo(z0.size()), hi(z0.size());
    nlp->bounds(lo.data(), hi.data(), nullptr, nullptr);
    Eigen::VectorXd zl = Eigen::VectorXd::Zero(z0.size()), zu = Eigen::VectorXd::Zero(z0.size());
    const double mu = options_.ipopt.mu_init;
    for (Eigen::Index i = 0; i < z0.size(); ++i) {
      if (lo(i) > -kNoBound) zl(i) = mu / std::max(z0(i) - lo(i), 1e-8);
      if (hi(i) < kNoBound) zu(i) = mu / std::max(hi(i) - z0(i), 1e-8);
    }
    nlp->setStartMultipliers(zl, zu);
  }

  void storeDuals(const SolveResult& r) {
    if (!options_.warm_start_duals || r.z_l.empty()) return;
    zl_.clear(), zu_.clear();
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      zl_.push_back(Eigen::Map<const VecX>(r.z_l.data() + k * NX));
      zu_.push_back(Eigen::Map<const VecX>(r.z_u.data() + k * NX));
    }
    if constexpr (NP > 0) {
      zl_p_ = Eigen::Map<const VecP>(r.z_l.data() + nodes_.size() * NX);
      zu_p_ = Eigen::Map<const VecP>(r.z_u.data() + nodes_.size() * NX);
    }
  }

  /// One EKF step of (P, [a]) over interval k at linearisation b; q_params adds the parameter
  /// random walk. Frozen parameters: pass b and p through asKnown(). Returns false when not
  /// positive definite / not finite.
  bool ekfStep(const typename Nlp::Block& b, const MatA& p, bool q_params, MatA* p_plus,
               MatA* p_next, const Interval& d) const {
    Eigen::VectorXd w(b.residuals.size());
    for (int i = 0; i < w.size(); ++i) w(i) = options_.loss.weight(b.residuals(i));
    Eigen::LLT<MatA> llt_p(p);
    if (llt_p.info() != Eigen::Success) return false;
    const MatA info = llt_p.solve(MatA::Identity()) + b.jac.transpose() * w.asDiagonal() * b.jac;
    Eigen::LLT<MatA> llt_i(0.5 * (info + info.transpose()));
    if (llt_i.info() != Eigen::Success) return false;
    *p_plus = llt_i.solve(MatA::Identity());
    MatA phi = MatA::Identity();
    phi.template topRows<NX>() = b.a;
    MatA q = MatA::Zero();
    const VecX s = model_.processSigma(d);
    q.template topLeftCorner<NX, NX>() = s.cwiseProduct(s).asDiagonal();
    if constexpr (NP > 0) {
      if (q_params) {
        const VecP sp = model_.parameterSigma(d);
        q.template bottomRightCorner<NP, NP>() = sp.cwiseProduct(sp).asDiagonal();
      }
    }
    *p_next = phi * (*p_plus) * phi.transpose() + q;
    *p_next = 0.5 * (*p_next + p_next->transpose());
    return p_plus->allFinite() && p_next->allFinite();
  }

  void propagateCovariance(const Nlp& nlp) {
    MatA p = arrival_cov_, p_plus, p_next, p_known;
    typename Nlp::Block b_known;
    for (int k = 0; k < nlp.numIntervals(); ++k) {
      const auto [b, pk] = asKnown(nlp.block(k), p, &b_known, &p_known);
      if (!ekfStep(*b, *pk, false, &p_plus, &p_next, intervals_[k])) {
        last_cov_ = arrival_cov_;
        return;
      }
      p = p_next;
    }
    last_cov_ = p;
  }

  /// Moves the arrival cost from node 0 to node 1 (interval 0 leaves). False = fell back.
  bool shiftArrival() {
    const VecA smoothed = stack(lin_x1_, p_);
    if (options_.arrival == ArrivalMode::kFixed) {
      arrival_mean_ = smoothed;
      return true;  // fixed by choice, not a fall-back
    }
    MatA p_plus, p_next, p_known;
    typename Nlp::Block b_known;
    const auto [b, p] = asKnown(lin_block0_, arrival_cov_, &b_known, &p_known);
    bool ok = lin_ok_ && ekfStep(*b, *p, true, &p_plus, &p_next, intervals_.front());
    VecA mean = smoothed;
    if (ok && options_.arrival_mean == ArrivalMean::kFiltered) {
      // z+ = z0* + P+ (P^-1 (a - z0*) - H^T psi(e)), frozen parameters as known
      Eigen::VectorXd psi(b->residuals.size());
      for (int i = 0; i < psi.size(); ++i) psi(i) = options_.loss.psi(b->residuals(i));
      Eigen::LLT<MatA> llt_p(*p);
      const VecA rhs = llt_p.solve(arrival_mean_ - lin_z0_) - b->jac.transpose() * psi;
      const VecA zp = lin_z0_ + p_plus * rhs;
      VecX xp = clampState(zp.template head<NX>());
      VecP pp;
      if constexpr (NP > 0) pp = clampParams(zp.template tail<NP>());
      std::vector<double> scratch(model_.residualCount(intervals_.front()));
      VecX next;
      model_.evaluate(xp, pp, intervals_.front(), &next, scratch.data());
      mean = stack(clampState(next), pp);
      ok = mean.allFinite();
    }
    MatA w;
    if (ok) ok = factor(p_next, &w);
    if (ok) {
      arrival_cov_ = p_next;
      arrival_weight_ = w;
      arrival_mean_ = mean;
      return true;
    }
    arrival_cov_ = p_fixed_;
    arrival_weight_ = fixed_weight_;
    arrival_mean_ = smoothed;
    return false;
  }

  Model model_;
  HorizonOptions options_;
  std::unique_ptr<NlpSolver> solver_;
  std::unique_ptr<NlpSolver> alternative_solver_;  ///< of solveUninformed(); null: solver_
  std::deque<Interval> intervals_;
  std::deque<VecX> nodes_;
  VecP p_;
  VecA arrival_mean_;
  MatA arrival_cov_, arrival_weight_, p_fixed_, fixed_weight_, last_cov_ = MatA::Identity();
  std::deque<VecX> zl_, zu_;
  VecP zl_p_, zu_p_;
  std::map<int, HessianPattern> patterns_;
  // Linearisation of interval 0 at the current trajectory (for the next shift).
  bool lin_ok_ = false;
  typename Nlp::Block lin_block0_;
  std::deque<typename Nlp::Block> prev_blocks_;  ///< linearisations at the current trajectory
  typename Nlp::Block new_block_;  ///< the newest interval at the prediction's start (Ceres)
  bool new_block_ok_ = false;
  std::vector<AdScalar<NA>> ad_scratch_;
  VecA lin_z0_;
  VecX lin_x1_;
  int arrival_fallbacks_ = 0;
  double last_objective_ = std::numeric_limits<double>::quiet_NaN();
  int frozen_from_ = 0, frozen_to_ = 0;                     ///< freezeParameters()
  std::array<bool, static_cast<std::size_t>(NP)> known_{};  ///< setKnownParameters()
  bool any_known_ = false;
};

}  // namespace motomu::mhe
