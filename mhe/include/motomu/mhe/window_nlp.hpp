#pragma once
/// @file window_nlp.hpp
/// The MHE window as an NLP with bounds only (no equality constraints), generic in the model.
///
/// Variables z = [x_0, x_1, ..., x_N, p]: the state at every window node (NX each) and the
/// window's constant parameters p (NP, may be 0). The process noise of interval k is not a
/// variable: it is eliminated as w_k = x_{k+1} - F(x_k, p; d_k), so the dynamics become a cost
/// term and the NLP has no equality constraints at all (multiple shooting with the noise
/// substituted, see docs/mhe.md for why this avoids Ipopt 3.11's restoration failures):
///
///   f(z) = 1/2 |W_a ([x_0; p] - a)|^2                    arrival cost, W_a^T W_a = P^-1
///        + sum_k 1/2 sum_i rho(e_ki(x_k, p))             measurement residuals (whitened)
///        + sum_k 1/2 |S_k^-1 (x_{k+1} - F(x_k, p; d_k))|^2   process noise, S_k = diag(sigma)
///
/// rho(e) = e^2, or the Huber function rho(e) = e^2 for |e| <= delta, 2 delta |e| - delta^2
/// beyond (so it equals the quadratic inside). setProcessLoss() gives selected components of
/// the whitened process noise r_k = S_k^-1 (x_{k+1} - F) a Huber loss of their own (e.g. the
/// increments of a random-walk state, so that a step stays a step):
///   sum_k 1/2 sum_i rho_i(r_ki)   instead of   sum_k 1/2 |r_k|^2   (rho_i = square when delta_i = 0). Derivatives are exact by forward AD of the
/// model (autodiff.hpp): the gradient from first derivatives; the Hessian either Gauss-Newton
/// (sum J^T W J, with the IRLS weight W = min(1, delta/|e|) for Huber) or exact (GN with the
/// true rho'' plus sum_i rho'(e_i)/2 grad^2 e_i, by second-order jets, Jet2). The sparsity pattern depends
/// only on N: block tridiagonal in the nodes plus dense rows for p.
///
/// The Model concept (see MotorcycleMheModel and the linear model of the tests):
/// @code
///   static constexpr int kStates, kParams;   using Interval = ...;
///   int residualCount(const Interval&) const;
///   template <class T> void evaluate(const Vec<T,NX>& x, const Vec<T,NP>& p, const Interval& d,
///                                    Vec<T,NX>* x_next, T* residuals) const;
///   Vec<double,NX> processSigma(const Interval&) const;     // std of w_k per state
///   Vec<double,NP> parameterSigma(const Interval&) const;   // random walk of p between windows
///   Vec<double,NX> stateLower(), stateUpper();  Vec<double,NP> paramLower(), paramUpper();
/// @endcode

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "motomu/mhe/autodiff.hpp"
#include "motomu/mhe/modes.hpp"
#include "motomu/mhe/nlp.hpp"

namespace motomu::mhe {

/// Huber helpers on a whitened residual e. delta <= 0 means plain least squares.
struct RobustLoss {
  double delta = 0.0;
  bool active() const { return delta > 0.0; }
  /// rho(e)
  double rho(double e) const {
    const double a = std::abs(e);
    return (!active() || a <= delta) ? e * e : 2.0 * delta * a - delta * delta;
  }
  /// rho'(e) / 2
  double psi(double e) const {
    if (!active() || std::abs(e) <= delta) return e;
    return e > 0 ? delta : -delta;
  }
  /// rho''(e) / 2 (exact), 0 beyond delta
  double curvature(double e) const { return (!active() || std::abs(e) <= delta) ? 1.0 : 0.0; }
  /// IRLS weight psi(e)/e, used by the Gauss-Newton Hessian and the arrival update.
  double weight(double e) const {
    const double a = std::abs(e);
    return (!active() || a <= delta) ? 1.0 : delta / a;
  }
  /// The rooted residual t(e) = sign(e) sqrt(rho(e)), so that t^2 = rho(e): the robust cost
  /// as a plain sum of squares (t = e inside delta), for least-squares solvers.
  double root(double e) const {
    const double a = std::abs(e);
    if (!active() || a <= delta) return e;
    return std::copysign(std::sqrt(2.0 * delta * a - delta * delta), e);
  }
  /// dt/de = rho'(e) / (2 t): 1 inside delta, delta / sqrt(2 delta |e| - delta^2) beyond.
  double rootDerivative(double e) const {
    const double a = std::abs(e);
    if (!active() || a <= delta) return 1.0;
    return delta / std::sqrt(2.0 * delta * a - delta * delta);
  }
};

/// Lower-triangle sparsity of the window Hessian; depends only on (NX, NP, N), so it is built
/// once per window length and shared by every solve with that length.
struct HessianPattern {
  int n = 0;                    ///< number of variables
  std::vector<int> rows, cols;  ///< triplets, row >= col
  std::vector<int> pos;         ///< n*n map (row, col) -> triplet index, -1 if structurally 0

  int at(int r, int c) const {
    if (r < c) std::swap(r, c);
    return pos[static_cast<std::size_t>(r) * n + c];
  }
  /// The triplet index of (r, c). @throws std::logic_error if (r, c) is structurally zero (a
  /// Hessian entry the pattern does not cover is a bug, never a silent write elsewhere).
  int slot(int r, int c) const {
    const int i = at(r, c);
    if (i < 0) {
      throw std::logic_error("HessianPattern: entry (" + std::to_string(r) + ", " +
                             std::to_string(c) + ") is not in the pattern");
    }
    return i;
  }

  /// Variables [x_0..x_N, p]: blocks (x_k,p)x(x_k,p) and (x_{k+1}, [x_k; p]) for every interval.
  static HessianPattern window(int nx, int np, int intervals) {
    HessianPattern h;
    h.n = (intervals + 1) * nx + np;
    h.pos.assign(static_cast<std::size_t>(h.n) * h.n, -1);
    auto add = [&](int r, int c) {
      if (r < c) std::swap(r, c);
      int& p = h.pos[static_cast<std::size_t>(r) * h.n + c];
      if (p >= 0) return;
      p = static_cast<int>(h.rows.size());
      h.rows.push_back(r);
      h.cols.push_back(c);
    };
    const int na = nx + np;
    auto local = [&](int k, int j) { return j < nx ? k * nx + j : (intervals + 1) * nx + j - nx; };
    for (int k = 0; k < intervals; ++k) {
      for (int a = 0; a < na; ++a)
        for (int b = 0; b < na; ++b) add(local(k, a), local(k, b));
      for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < na; ++j) add((k + 1) * nx + i, local(k, j));
        add((k + 1) * nx + i, (k + 1) * nx + i);
      }
    }
    return h;
  }
};

template <class Model>
class WindowNlp : public Nlp, public LeastSquaresView {
 public:
  static constexpr int NX = Model::kStates;
  static constexpr int NP = Model::kParams;
  static constexpr int NA = NX + NP;  ///< arrival / local block size (x_k, p)
  using Interval = typename Model::Interval;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecP = Eigen::Matrix<double, NP, 1>;
  using VecA = Eigen::Matrix<double, NA, 1>;
  using MatA = Eigen::Matrix<double, NA, NA>;
  using MatXA = Eigen::Matrix<double, NX, NA>;
  using RowsA = Eigen::Matrix<double, Eigen::Dynamic, NA>;

  /// `intervals` (N >= 1 of them) must outlive the NLP. `arrival_mean` = a, `arrival_weight`
  /// = W_a (any square root of P^-1, e.g. L^-1 for P = L L^T).
  /// `pattern` (optional) must be HessianPattern::window(NX, NP, N) and outlive the NLP.
  WindowNlp(const Model& model, const std::vector<const Interval*>& intervals,
            const VecA& arrival_mean, const MatA& arrival_weight, RobustLoss loss,
            HessianMode hessian, const HessianPattern* pattern = nullptr)
      : model_(model),
        intervals_(intervals),
        arrival_mean_(arrival_mean),
        arrival_weight_(arrival_weight),
        arrival_info_(arrival_weight.transpose() * arrival_weight),
        loss_(loss),
        hessian_mode_(hessian) {
    if (intervals_.empty()) throw std::invalid_argument("WindowNlp: no interval");
    const int n_int = numIntervals();
    n_ = (n_int + 1) * NX + NP;
    blocks_.resize(n_int);
    for (int k = 0; k < n_int; ++k) {
      blocks_[k].residuals.resize(model_.residualCount(*intervals_[k]));
      const VecX s = model_.processSigma(*intervals_[k]);
      blocks_[k].inv_sigma = s.cwiseInverse();
      if (!(s.array() > 0.0).all() || !s.allFinite())
        throw std::invalid_argument("WindowNlp: process sigma must be positive");
    }
    if (pattern) {
      if (pattern->n != n_) throw std::invalid_argument("WindowNlp: pattern of another length");
      pattern_ = pattern;
    } else {
      own_pattern_ = HessianPattern::window(NX, NP, n_int);
      pattern_ = &own_pattern_;
    }
    start_.setZero(n_);
  }

  int numIntervals() const { return static_cast<int>(intervals_.size()); }
  int nodeIndex(int node, int i) const { return node * NX + i; }
  int paramIndex(int i) const { return (numIntervals() + 1) * NX + i; }

  void setStart(const Eigen::VectorXd& z) {
    if (z.size() != n_) throw std::invalid_argument("WindowNlp::setStart: wrong size");
    start_ = z;
  }
  /// Bounds of the window parameters for this NLP instead of the model's (lo = hi fixes one).
  /// @throws std::invalid_argument if lo > hi anywhere or outside the model's bounds.
  void setParameterBounds(const VecP& lo, const VecP& hi) {
    const VecP mlo = model_.paramLower(), mhi = model_.paramUpper();
    for (int i = 0; i < NP; ++i) {
      if (!(lo(i) <= hi(i)) || lo(i) < mlo(i) || hi(i) > mhi(i))
        throw std::invalid_argument("WindowNlp::setParameterBounds: bounds not inside the model's");
    }
    param_lower_ = lo, param_upper_ = hi;
  }
  /// Huber thresholds delta_i of the whitened process-noise components (0: quadratic, the
  /// default for every component). Any delta_i > 0 makes the cost, gradient and Hessian use
  /// rho_i (Gauss-Newton: IRLS weight min(1, delta_i/|r_i|)).
  /// @throws std::invalid_argument if a delta is negative or not finite.
  void setProcessLoss(const VecX& delta) {
    if (!delta.allFinite() || (delta.array() < 0.0).any())
      throw std::invalid_argument("WindowNlp::setProcessLoss: delta must be finite and >= 0");
    for (int i = 0; i < NX; ++i) process_loss_[i].delta = delta(i);
    process_robust_ = (delta.array() > 0.0).any();
    have_values_ = have_jacobians_ = false;
  }
  /// The Gauss-Newton Hessian's weight of a robust process-loss component: the IRLS weight
  /// psi(r)/r = min(1, delta/|r|) (default; positive definite, as for the measurements) or the
  /// loss's own curvature rho''/2 (1 inside delta, 0 beyond: Newton on the piecewise
  /// quadratic, which moves a step between nodes in a few iterations where the IRLS weights
  /// converge only linearly; singular where only such terms bind a variable).
  void setProcessLossCurvature(bool exact) { process_exact_curvature_ = exact; }
  /// Whether objective() evaluates the Jacobians too (default true; see objective()).
  void setJacobianWithObjective(bool on) { jacobian_with_objective_ = on; }
  void setStartMultipliers(const Eigen::VectorXd& z_l, const Eigen::VectorXd& z_u) {
    if (z_l.size() != n_ || z_u.size() != n_)
      throw std::invalid_argument("WindowNlp::setStartMultipliers: wrong size");
    start_zl_ = z_l, start_zu_ = z_u;
  }

  // --- Nlp ---------------------------------------------------------------------------------
  int numVariables() const override { return n_; }
  int numConstraints() const override { return 0; }
  int numJacobianNonzeros() const override { return 0; }
  int numHessianNonzeros() const override { return static_cast<int>(pattern_->rows.size()); }

  void bounds(double* x_l, double* x_u, double*, double*) const override {
    const VecX lo = model_.stateLower(), hi = model_.stateUpper();
    for (int k = 0; k <= numIntervals(); ++k)
      for (int i = 0; i < NX; ++i) x_l[nodeIndex(k, i)] = lo(i), x_u[nodeIndex(k, i)] = hi(i);
    const VecP plo = param_lower_.value_or(model_.paramLower());
    const VecP phi = param_upper_.value_or(model_.paramUpper());
    for (int i = 0; i < NP; ++i) x_l[paramIndex(i)] = plo(i), x_u[paramIndex(i)] = phi(i);
  }
  void startingPoint(double* x) const override {
    for (int i = 0; i < n_; ++i) x[i] = start_(i);
  }
  bool startingMultipliers(double* z_l, double* z_u, double*) const override {
    if (start_zl_.size() != n_) return false;
    for (int i = 0; i < n_; ++i) z_l[i] = start_zl_(i), z_u[i] = start_zu_(i);
    return true;
  }
  bool objective(const double* x, bool new_x, double* f) override {
    // Ipopt's full steps are nearly always accepted, and the gradient at the trial point is
    // asked for next: evaluating the Jacobians right away saves a separate value pass.
    if (!(jacobian_with_objective_ ? ensureJacobians(x, new_x) : ensureValues(x, new_x)))
      return false;
    *f = f_;
    return std::isfinite(f_);
  }
  bool gradient(const double* x, bool new_x, double* grad) override {
    if (!ensureJacobians(x, new_x)) return false;
    Eigen::Map<Eigen::VectorXd> g(grad, n_);
    g.setZero();
    // Arrival: W_a^T W_a ([x_0; p] - a)
    const VecA ga = arrival_info_ * (arrivalVector() - arrival_mean_);
    addLocal(ga, 0, &g);
    for (int k = 0; k < numIntervals(); ++k) {
      const Block& b = blocks_[k];
      // Measurements: J_m^T psi(e)
      Eigen::VectorXd psi(b.residuals.size());
      for (int i = 0; i < psi.size(); ++i) psi(i) = loss_.psi(b.residuals(i));
      VecA gl = b.jac.transpose() * psi;
      // Process noise r = S^-1 (x_{k+1} - F): d/dx_{k+1} = S^-1 r, d/d(x_k,p) = -A^T S^-1 r
      // (S^-1 psi(r) with a robust process loss)
      const VecX sr = processScaledResidual(b);
      gl -= b.a.transpose() * sr;
      addLocal(gl, k, &g);
      for (int i = 0; i < NX; ++i) g(nodeIndex(k + 1, i)) += sr(i);
    }
    return g.allFinite();
  }
  bool constraints(const double*, bool, double*) override { return true; }
  bool jacobian(const double*, bool, int*, int*, double*) override { return true; }

  bool hessian(const double* x, bool new_x, double sigma_f, const double*, int* rows, int* cols,
               double* values) override {
    if (!values) {
      std::copy(pattern_->rows.begin(), pattern_->rows.end(), rows);
      std::copy(pattern_->cols.begin(), pattern_->cols.end(), cols);
      return true;
    }
    if (!ensureJacobians(x, new_x)) return false;
    EvalTimer timer(&eval_us_);
    std::fill(values, values + pattern_->rows.size(), 0.0);
    addLocalMatrix(arrival_info_, 0, values);
    for (int k = 0; k < numIntervals(); ++k) {
      const Block& b = blocks_[k];
      // Measurement part on (x_k, p): J^T diag(w) J (GN) or J^T diag(rho''/2) J (exact).
      Eigen::VectorXd w(b.residuals.size());
      for (int i = 0; i < w.size(); ++i)
        w(i) = hessian_mode_ == HessianMode::kExact ? loss_.curvature(b.residuals(i))
                                                    : loss_.weight(b.residuals(i));
      MatA hl = b.jac.transpose() * w.asDiagonal() * b.jac;
      // Process-noise part: r = S^-1 (x_{k+1} - F); J_r = [-S^-1 A | S^-1] (weighted by the
      // IRLS weight or the curvature of a robust process loss).
      const VecX s2 = processHessianWeight(b);
      hl += b.a.transpose() * s2.asDiagonal() * b.a;
      if (hessian_mode_ == HessianMode::kExact) {
        if (!secondOrder(k, &hl)) return false;
      }
      addLocalMatrix(hl, k, values);
      // Cross terms (x_{k+1}, [x_k; p]) = -S^-2 A and (x_{k+1}, x_{k+1}) = S^-2.
      const MatXA cross = -(s2.asDiagonal() * b.a);
      for (int i = 0; i < NX; ++i) {
        const int gi = nodeIndex(k + 1, i);
        for (int j = 0; j < NA; ++j) addEntry(gi, localIndex(k, j), cross(i, j), values);
        addEntry(gi, gi, s2(i), values);
      }
    }
    for (std::size_t e = 0; e < pattern_->rows.size(); ++e) values[e] *= sigma_f;
    return std::all_of(values, values + pattern_->rows.size(),
                       [](double v) { return std::isfinite(v); });
  }

  // --- LeastSquaresView ----------------------------------------------------------------------
  // The same cost as a sum of squares: parameter blocks x_0 .. x_N (NX each) and p (NP, if
  // any); residual block 0 the arrival W_a ([x_0; p] - a) on (x_0, p), residual block 1 + k
  // interval k on (x_k, p, x_{k+1}):
  //   [ t(e_k(x_k, p)) ;  t_i(S_k^-1 (x_{k+1} - F(x_k, p; d_k))) ]
  // with the rooted Huber residual t (RobustLoss::root, t^2 = rho), so 1/2 sum |r_b|^2 = f.
  // Jacobians by the same forward AD of the model as gradient() and hessian().
  LeastSquaresView* leastSquares() override { return this; }
  int numParameterBlocks() const override { return numIntervals() + 1 + (NP > 0 ? 1 : 0); }
  int parameterBlockStart(int i) const override { return i * NX; }
  int parameterBlockSize(int i) const override { return i <= numIntervals() ? NX : NP; }
  int numResidualBlocks() const override { return numIntervals() + 1; }
  int residualBlockSize(int b) const override {
    return b == 0 ? NA : static_cast<int>(blocks_[b - 1].residuals.size()) + NX;
  }
  std::vector<int> residualBlockParameters(int b) const override {
    const int pb = numIntervals() + 1;
    if (b == 0) return NP > 0 ? std::vector<int>{0, pb} : std::vector<int>{0};
    return NP > 0 ? std::vector<int>{b - 1, pb, b} : std::vector<int>{b - 1, b};
  }
  bool evaluateResidualBlock(int b, const double* const* parameters, double* residuals,
                             double** jacobians) override {
    EvalTimer timer(&eval_us_);
    // Row-major (Eigen wants a single column col-major; the layout is the same).
    using RowMajorXX =
        Eigen::Matrix<double, Eigen::Dynamic, NX, NX == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
    using RowMajorXP =
        Eigen::Matrix<double, Eigen::Dynamic, NP, NP <= 1 ? Eigen::ColMajor : Eigen::RowMajor>;
    const VecX xk = Eigen::Map<const VecX>(parameters[0]);
    VecP p;
    if constexpr (NP > 0) p = Eigen::Map<const VecP>(parameters[1]);
    if (b == 0) {
      VecA z;
      z.template head<NX>() = xk;
      if constexpr (NP > 0) z.template tail<NP>() = p;
      Eigen::Map<VecA> r(residuals);
      r = arrival_weight_ * (z - arrival_mean_);
      if (jacobians && jacobians[0])
        Eigen::Map<RowMajorXX>(jacobians[0], NA, NX) = arrival_weight_.template leftCols<NX>();
      if constexpr (NP > 0) {
        if (jacobians && jacobians[1])
          Eigen::Map<RowMajorXP>(jacobians[1], NA, NP) = arrival_weight_.template rightCols<NP>();
      }
      return r.allFinite();
    }
    const int k = b - 1;
    const Block& blk = blocks_[k];
    const int m = static_cast<int>(blk.residuals.size());
    const VecX x1 = Eigen::Map<const VecX>(parameters[NP > 0 ? 2 : 1]);
    double* jx0 = jacobians ? jacobians[0] : nullptr;
    double* jp = (jacobians && NP > 0) ? jacobians[1] : nullptr;
    double* jx1 = jacobians ? jacobians[NP > 0 ? 2 : 1] : nullptr;
    // The linearisation of interval k at [x_k; p]: one of the last two computed here (a
    // rejected trial point asks for values only, an accepted one then for Jacobians at the
    // same point: one AD pass for both; Ceres' solution is the point before its last, the
    // confirming, trial step, which linearizeAt() then finds here), the shifted window's seed
    // at the warm start, or a new AD pass into the older of the two slots.
    VecA at;
    at.template head<NX>() = xk;
    if constexpr (NP > 0) at.template tail<NP>() = p;
    if (lsq_blocks_.empty()) {
      lsq_blocks_.resize(2 * blocks_.size());
      for (std::size_t i = 0; i < lsq_blocks_.size(); ++i) lsq_blocks_[i] = blocks_[i / 2];
      lsq_valid_.assign(lsq_blocks_.size(), false);
      lsq_newest_.assign(blocks_.size(), 0);
    }
    const Block* cached = cachedLinearisation(k, at);
    if (!cached && !seeded_.empty() && seeded_[k] && seeds_[k].at == at) cached = &seeds_[k];
    if (!cached) {
      const int slot = 1 - lsq_newest_[static_cast<std::size_t>(k)];
      Block& c = lsq_blocks_[static_cast<std::size_t>(2 * k + slot)];
      linearise(model_, *intervals_[k], xk, p, &c, &ad_residuals_);
      lsq_valid_[static_cast<std::size_t>(2 * k + slot)] = true;
      lsq_newest_[static_cast<std::size_t>(k)] = slot;
      cached = &c;
    }
    const Block& c = *cached;
    const bool ok_lin = c.residuals.allFinite() && c.next.allFinite();
    bool ok = ok_lin;
    for (int i = 0; i < m; ++i) residuals[i] = loss_.root(c.residuals(i));
    for (int i = 0; i < NX; ++i)
      residuals[m + i] = process_loss_[i].root(blk.inv_sigma(i) * (x1(i) - c.next(i)));
    if (jx0 || jp || jx1) {
      const int rows = m + NX;
      Eigen::Map<RowMajorXX> j0(jx0, jx0 ? rows : 0, NX), j1(jx1, jx1 ? rows : 0, NX);
      Eigen::Map<RowMajorXP> j2(jp, jp ? rows : 0, NP);
      if (jx1) j1.setZero();
      auto put = [&](int row, double scale, const auto& g) {
        if (jx0) j0.row(row) = scale * g.template head<NX>();
        if constexpr (NP > 0) {
          if (jp) j2.row(row) = scale * g.template tail<NP>();
        }
      };
      for (int i = 0; i < m; ++i) put(i, loss_.rootDerivative(c.residuals(i)), c.jac.row(i));
      for (int i = 0; i < NX; ++i) {
        const double s = blk.inv_sigma(i);
        const double dt = process_loss_[i].rootDerivative(s * (x1(i) - c.next(i)));
        put(m + i, -dt * s, c.a.row(i));
        if (jx1) j1(m + i, i) = dt * s;
      }
      if (jx0) ok = ok && j0.allFinite();
      if (jx1) ok = ok && j1.allFinite();
      if (jp) ok = ok && j2.allFinite();
    }
    for (int i = 0; i < m + NX; ++i) ok = ok && std::isfinite(residuals[i]);
    return ok;
  }

  // --- Access for tests and the arrival update ------------------------------------------------
  /// Linearisation of interval k at the current point.
  struct Block {
    Eigen::VectorXd residuals;  ///< whitened measurement residuals e_ki
    RowsA jac;                  ///< d e / d[x_k; p]
    VecX defect;                ///< x_{k+1} - F(x_k, p)
    MatXA a;                    ///< dF / d[x_k; p]
    VecX inv_sigma;             ///< S_k^-1 diagonal
    VecX next;                  ///< F(x_k, p)
    VecA at;                    ///< the point [x_k; p] of this linearisation
  };

  /// The linearisation of interval d at [x; p] by one forward-AD pass of the model: the
  /// residuals e and de/d[x; p], F and dF/d[x; p], and the point (`scratch`: the AD residuals,
  /// reused). `out->residuals` is resized to the interval's residual count.
  static void linearise(const Model& model, const Interval& d, const VecX& x, const VecP& p,
                        Block* out, std::vector<AdScalar<NA>>* scratch) {
    using T = AdScalar<NA>;
    const int m = model.residualCount(d);
    Eigen::Matrix<T, NX, 1> xa, next;
    Eigen::Matrix<T, NP, 1> pa;
    for (int i = 0; i < NX; ++i) xa(i) = T(x(i), NA, i);
    for (int i = 0; i < NP; ++i) pa(i) = T(p(i), NA, NX + i);
    scratch->assign(static_cast<std::size_t>(m), T(0.0));
    model.evaluate(xa, pa, d, &next, scratch->data());
    out->residuals.resize(m);
    out->jac.resize(m, NA);
    for (int i = 0; i < m; ++i) {
      out->residuals(i) = (*scratch)[static_cast<std::size_t>(i)].value();
      out->jac.row(i) = derivativesOf((*scratch)[static_cast<std::size_t>(i)]).transpose();
    }
    for (int i = 0; i < NX; ++i) {
      out->next(i) = next(i).value();
      out->a.row(i) = derivativesOf(next(i)).transpose();
    }
    out->at.template head<NX>() = x;
    if constexpr (NP > 0) out->at.template tail<NP>() = p;
  }

  /// Offers the linearisation of interval k from an earlier NLP over the same interval data
  /// (the shifted previous window): used instead of a new AD pass whenever [x_k; p] equals
  /// its point exactly, as it does at the warm start.
  void seedBlock(int k, const Block& b) {
    if (k < 0 || k >= numIntervals() || b.residuals.size() != blocks_[k].residuals.size()) return;
    if (seeds_.empty()) seeds_.resize(blocks_.size());
    seeds_[k] = b;
    seeded_.resize(blocks_.size(), false);
    seeded_[k] = true;
  }

  /// Residuals and Jacobians of every interval at z (reuses the cache when z is the point of
  /// the last evaluation). False when something is not finite.
  bool linearizeAt(const Eigen::VectorXd& z) {
    if (have_jacobians_ && z.size() == z_.size() && z == z_) return jacobians_ok_;
    return ensureJacobians(z.data(), true);
  }
  const Block& block(int k) const { return blocks_[k]; }
  /// Wall time spent in this NLP's model evaluations and Hessian assembly, microseconds.
  double evaluationMicroseconds() const { return eval_us_; }

  /// All whitened residuals of the cost in a fixed order (arrival, then per interval the
  /// measurement residuals and the process-noise residuals), at z. For tests.
  Eigen::VectorXd residualVector(const Eigen::VectorXd& z) {
    ensureValues(z.data(), true);
    std::vector<double> r;
    const VecA ea = arrival_weight_ * (arrivalVector() - arrival_mean_);
    for (int i = 0; i < NA; ++i) r.push_back(ea(i));
    for (const Block& b : blocks_) {
      for (int i = 0; i < b.residuals.size(); ++i) r.push_back(b.residuals(i));
      const VecX sr = b.inv_sigma.asDiagonal() * b.defect;
      for (int i = 0; i < NX; ++i) r.push_back(sr(i));
    }
    return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  }
  /// Dense lower-triangle-expanded Hessian at z (symmetric), for tests and covariance.
  Eigen::MatrixXd denseHessian(const Eigen::VectorXd& z) {
    std::vector<double> v(pattern_->rows.size());
    hessian(z.data(), true, 1.0, nullptr, nullptr, nullptr, v.data());
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n_, n_);
    for (std::size_t e = 0; e < v.size(); ++e) {
      h(pattern_->rows[e], pattern_->cols[e]) += v[e];
      if (pattern_->rows[e] != pattern_->cols[e]) h(pattern_->cols[e], pattern_->rows[e]) += v[e];
    }
    return h;
  }

 private:
  VecA arrivalVector() const {
    VecA v;
    v.template head<NX>() = z_.template head<NX>();
    if constexpr (NP > 0) v.template tail<NP>() = z_.template tail<NP>();
    return v;
  }
  VecX node(int k) const { return z_.template segment<NX>(k * NX); }
  VecP params() const {
    VecP p;
    if constexpr (NP > 0) p = z_.template tail<NP>();
    return p;
  }
  /// Global index of local coordinate j of block k ([x_k; p]).
  int localIndex(int k, int j) const { return j < NX ? nodeIndex(k, j) : paramIndex(j - NX); }

  void addLocal(const VecA& gl, int k, Eigen::Map<Eigen::VectorXd>* g) const {
    for (int j = 0; j < NA; ++j) (*g)(localIndex(k, j)) += gl(j);
  }
  void addEntry(int r, int c, double v, double* values) const { values[pattern_->slot(r, c)] += v; }
  /// Adds a symmetric local block on [x_k; p] into the lower triangle.
  void addLocalMatrix(const MatA& hl, int k, double* values) const {
    for (int a = 0; a < NA; ++a)
      for (int b = 0; b < NA; ++b) {
        const int ga = localIndex(k, a), gb = localIndex(k, b);
        if (ga >= gb) values[pattern_->slot(ga, gb)] += hl(a, b);
      }
  }

  /// 1/2 sum_i rho_i(r_i) of the block's whitened process noise r = S^-1 defect.
  double processCost(const Block& b) const {
    if (!process_robust_) return 0.5 * b.inv_sigma.cwiseProduct(b.defect).squaredNorm();
    double f = 0.0;
    for (int i = 0; i < NX; ++i) f += 0.5 * process_loss_[i].rho(b.inv_sigma(i) * b.defect(i));
    return f;
  }
  /// S^-1 psi(r): the gradient of processCost() with respect to x_{k+1}.
  VecX processScaledResidual(const Block& b) const {
    if (!process_robust_) return b.inv_sigma.cwiseProduct(b.inv_sigma).cwiseProduct(b.defect);
    VecX v;
    for (int i = 0; i < NX; ++i)
      v(i) = b.inv_sigma(i) * process_loss_[i].psi(b.inv_sigma(i) * b.defect(i));
    return v;
  }
  /// S^-2 times the IRLS weight (Gauss-Newton) or the curvature (exact) of rho_i at r_i.
  VecX processHessianWeight(const Block& b) const {
    const VecX s2 = b.inv_sigma.cwiseProduct(b.inv_sigma);
    if (!process_robust_) return s2;
    VecX w;
    for (int i = 0; i < NX; ++i) {
      const double r = b.inv_sigma(i) * b.defect(i);
      const bool exact = hessian_mode_ == HessianMode::kExact || process_exact_curvature_;
      w(i) = s2(i) * (exact ? process_loss_[i].curvature(r) : process_loss_[i].weight(r));
    }
    return w;
  }

  bool loadX(const double* x, bool new_x) {
    if (!new_x && have_x_) return false;
    z_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
    have_x_ = true;
    have_values_ = have_jacobians_ = false;
    return true;
  }

  /// Adds the wall time of its scope to eval_us_ (where the time of a solve goes).
  struct EvalTimer {
    explicit EvalTimer(double* acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
    ~EvalTimer() {
      *acc_ +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0_).count();
    }
    double* acc_;
    std::chrono::steady_clock::time_point t0_;
  };

  bool ensureValues(const double* x, bool new_x) {
    loadX(x, new_x);
    if (have_values_) return values_ok_;
    EvalTimer timer(&eval_us_);
    const VecP p = params();
    double f = 0.5 * (arrival_weight_ * (arrivalVector() - arrival_mean_)).squaredNorm();
    for (int k = 0; k < numIntervals(); ++k) {
      Block& b = blocks_[k];
      VecX next;
      model_.evaluate(node(k), p, *intervals_[k], &next, b.residuals.data());
      b.defect = node(k + 1) - next;
      for (int i = 0; i < b.residuals.size(); ++i) f += 0.5 * loss_.rho(b.residuals(i));
      f += processCost(b);
    }
    f_ = f;
    have_values_ = true;
    values_ok_ = std::isfinite(f_);
    return values_ok_;
  }

  bool ensureJacobians(const double* x, bool new_x) {
    loadX(x, new_x);
    if (have_jacobians_) return jacobians_ok_;
    EvalTimer timer(&eval_us_);
    using T = AdScalar<NA>;
    const VecP p = params();
    Eigen::Matrix<T, NX, 1> xa;
    Eigen::Matrix<T, NP, 1> pa;
    std::vector<T> res;
    double f = 0.5 * (arrival_weight_ * (arrivalVector() - arrival_mean_)).squaredNorm();
    bool ok = true;
    for (int k = 0; k < numIntervals(); ++k) {
      Block& b = blocks_[k];
      const VecX xk = node(k);
      b.at.template head<NX>() = xk;
      if constexpr (NP > 0) b.at.template tail<NP>() = p;
      const Block* seed = (!seeded_.empty() && seeded_[k] && seeds_[k].at == b.at)
                              ? &seeds_[k]
                              : cachedLinearisation(k, b.at);
      if (seed) {
        b.residuals = seed->residuals;
        b.jac = seed->jac;
        b.a = seed->a;
        b.next = seed->next;
        b.defect = node(k + 1) - b.next;
        for (int i = 0; i < b.residuals.size(); ++i) f += 0.5 * loss_.rho(b.residuals(i));
        f += processCost(b);
        ok = ok && b.jac.allFinite() && b.a.allFinite();
        continue;
      }
      for (int i = 0; i < NX; ++i) xa(i) = T(xk(i), NA, i);
      for (int i = 0; i < NP; ++i) pa(i) = T(p(i), NA, NX + i);
      Eigen::Matrix<T, NX, 1> next;
      res.assign(b.residuals.size(), T(0.0));
      model_.evaluate(xa, pa, *intervals_[k], &next, res.data());
      b.jac.resize(b.residuals.size(), NA);
      for (int i = 0; i < b.residuals.size(); ++i) {
        b.residuals(i) = res[i].value();
        b.jac.row(i) = derivativesOf(res[i]).transpose();
      }
      for (int i = 0; i < NX; ++i) {
        b.next(i) = next(i).value();
        b.defect(i) = z_(nodeIndex(k + 1, i)) - b.next(i);
        b.a.row(i) = derivativesOf(next(i)).transpose();
      }
      for (int i = 0; i < b.residuals.size(); ++i) f += 0.5 * loss_.rho(b.residuals(i));
      f += processCost(b);
      ok = ok && b.jac.allFinite() && b.a.allFinite();
    }
    f_ = f;
    have_values_ = true;
    values_ok_ = std::isfinite(f_);
    have_jacobians_ = true;
    jacobians_ok_ = ok && values_ok_;
    return jacobians_ok_;
  }

  /// evaluateResidualBlock()'s linearisation of interval k at the point `at`, or null.
  const Block* cachedLinearisation(int k, const VecA& at) const {
    if (lsq_valid_.empty()) return nullptr;
    for (int slot = 0; slot < 2; ++slot) {
      const auto i = static_cast<std::size_t>(2 * k + slot);
      if (lsq_valid_[i] && lsq_blocks_[i].at == at) return &lsq_blocks_[i];
    }
    return nullptr;
  }

  /// Derivative vector of an AD scalar; zero when it was never touched by a variable.
  static Eigen::Matrix<double, NA, 1> derivativesOf(const AdScalar<NA>& v) {
    if (v.derivatives().size() == 0) return Eigen::Matrix<double, NA, 1>::Zero();
    return v.derivatives();
  }

  /// Adds sum_i psi(e_i) grad^2 e_i - sum_j (S^-2 defect)_j grad^2 F_j on [x_k; p], the
  /// second-order part of the exact Hessian, by second-order forward AD (Jet2).
  bool secondOrder(int k, MatA* hl) const {
    using J = Jet2<NA>;
    const Block& b = blocks_[k];
    const VecX xk = node(k);
    const VecP p = params();
    Eigen::Matrix<J, NX, 1> xa;
    Eigen::Matrix<J, NP, 1> pa;
    for (int i = 0; i < NX; ++i) xa(i) = J::variable(xk(i), i);
    for (int i = 0; i < NP; ++i) pa(i) = J::variable(p(i), NX + i);
    Eigen::Matrix<J, NX, 1> next;
    std::vector<J> res(b.residuals.size());
    model_.evaluate(xa, pa, *intervals_[k], &next, res.data());
    MatA h = MatA::Zero();
    for (int i = 0; i < b.residuals.size(); ++i) h += loss_.psi(b.residuals(i)) * res[i].H;
    const VecX s2d = processScaledResidual(b);
    for (int j = 0; j < NX; ++j) h -= s2d(j) * next(j).H;
    if (!h.allFinite()) return false;
    *hl += 0.5 * (h + h.transpose());
    return true;
  }

  const Model& model_;
  std::vector<const Interval*> intervals_;
  VecA arrival_mean_;
  MatA arrival_weight_, arrival_info_;
  RobustLoss loss_;
  std::array<RobustLoss, NX> process_loss_{};  ///< setProcessLoss(); quadratic by default
  bool process_robust_ = false;
  bool process_exact_curvature_ = false;  ///< setProcessLossCurvature()
  HessianMode hessian_mode_;
  std::optional<VecP> param_lower_, param_upper_;  ///< setParameterBounds(), else the model's
  int n_ = 0;
  std::vector<Block> blocks_;
  std::vector<Block> seeds_;
  std::vector<AdScalar<NA>> ad_residuals_;  ///< scratch of evaluateResidualBlock()
  /// evaluateResidualBlock()'s last two linearisations per interval (slots 2k, 2k + 1).
  std::vector<Block> lsq_blocks_;
  std::vector<bool> lsq_valid_;
  std::vector<int> lsq_newest_;  ///< per interval: the slot written last
  std::vector<bool> seeded_;
  HessianPattern own_pattern_;
  const HessianPattern* pattern_ = nullptr;
  Eigen::VectorXd start_, start_zl_, start_zu_;
  Eigen::VectorXd z_;
  double f_ = 0.0;
  double eval_us_ = 0.0;
  bool jacobian_with_objective_ = true;
  bool have_x_ = false, have_values_ = false, have_jacobians_ = false;
  bool values_ok_ = false, jacobians_ok_ = false;
};

}  // namespace motomu::mhe
