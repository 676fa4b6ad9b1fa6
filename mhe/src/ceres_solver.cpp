/// @file ceres_solver.cpp
/// CeresSolver: the Nlp's LeastSquaresView as a ceres::Problem (built once per layout and
/// reused), solved by Levenberg-Marquardt with the NLP's bounds, or by ceres::TinySolver on the
/// compressed residual blocks (CeresOptions::minimizer "tiny"). All Ceres headers stay here.

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "motomu/mhe/nlp.hpp"

namespace motomu::mhe {

namespace {

using Clock = std::chrono::steady_clock;

/// At most this many layouts are kept (a window that grows after each restart needs N + 1).
constexpr std::size_t kMaxLayouts = 64;

}  // namespace

void CeresOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ceres option ") + name + " must be > 0");
  };
  if (max_iterations < 1) throw std::invalid_argument("ceres option max_iterations must be >= 1");
  positive(function_tolerance, "function_tolerance");
  positive(gradient_tolerance, "gradient_tolerance");
  positive(parameter_tolerance, "parameter_tolerance");
  if (linear_solver != "dense-qr" && linear_solver != "dense-normal-cholesky" &&
      linear_solver != "sparse-normal-cholesky")
    throw std::invalid_argument(
        "ceres option linear_solver must be dense-qr, dense-normal-cholesky or "
        "sparse-normal-cholesky");
  if (!std::isfinite(budget_ms)) throw std::invalid_argument("budget_ms must be finite");
  if (minimizer != "trust-region" && minimizer != "tiny")
    throw std::invalid_argument("ceres option minimizer must be trust-region or tiny");
}

namespace {

/// TinySolver's function on a LeastSquaresView: x is the whole NLP vector, the residuals are
/// every block compressed to (its variables + 1) rows (see CeresSolver in nlp.hpp), evaluated
/// at the projection of x onto [lower, upper]. Jacobian columns of the variables outside the
/// box, and of the held ones while zero_held, are zero. Scratch is per residual block, sized
/// once per layout, so an evaluation does not allocate.
class TinyFunction {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };

  struct Block {
    int rows = 0, cols = 0, offset = 0;  ///< residuals of the view, variables, first output row
    std::vector<int> params;             ///< parameter blocks
    std::vector<int> columns;            ///< variable of each local column
    Eigen::VectorXd r, g, t, y;
    Eigen::MatrixXd jac, a, root, perm;
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac_param;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
  };

  /// The layout of `v` (its parameter blocks and residual blocks) for `n` variables.
  void setup(int n, const LeastSquaresView& v) {
    n_ = n;
    blocks_.clear();
    start_.clear(), size_.clear();
    for (int i = 0; i < v.numParameterBlocks(); ++i) {
      start_.push_back(v.parameterBlockStart(i));
      size_.push_back(v.parameterBlockSize(i));
    }
    int offset = 0;
    for (int b = 0; b < v.numResidualBlocks(); ++b) {
      Block k;
      k.rows = v.residualBlockSize(b);
      k.params = v.residualBlockParameters(b);
      for (int i : k.params) {
        const int size = size_[static_cast<std::size_t>(i)];
        for (int c = 0; c < size; ++c) k.columns.push_back(start_[static_cast<std::size_t>(i)] + c);
        k.jac_param.emplace_back(k.rows, size);
      }
      k.cols = static_cast<int>(k.columns.size());
      k.offset = offset;
      offset += k.cols + 1;
      k.r.resize(k.rows);
      k.jac.resize(k.rows, k.cols);
      k.a.resize(k.cols, k.cols);
      k.root.resize(k.cols, k.cols);
      k.perm.resize(k.cols, k.cols);
      k.g.resize(k.cols), k.t.resize(k.cols), k.y.resize(k.cols);
      blocks_.push_back(std::move(k));
    }
    num_residuals_ = offset;
    xp_.resize(static_cast<std::size_t>(n));
    outside_.resize(static_cast<std::size_t>(n));
    param_ptrs_.resize(start_.size());
  }

  int NumResiduals() const { return num_residuals_; }
  int NumParameters() const { return n_; }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    for (int i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double lo = (*lower)[u], hi = (*upper)[u];
      xp_[u] = std::min(std::max(x[i], lo), hi);
      outside_[u] = x[i] < lo || x[i] > hi || (zero_held && (*held)[u]);
    }
    for (std::size_t i = 0; i < start_.size(); ++i) param_ptrs_[i] = xp_.data() + start_[i];
    if (jacobian)
      std::fill(jacobian, jacobian + static_cast<std::size_t>(num_residuals_) * n_, 0.0);
    bool ok = true;
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      Block& k = blocks_[bi];
      const double* params[8];
      double* jacs[8];
      const std::size_t np = k.params.size();
      if (np > 8) return false;
      for (std::size_t j = 0; j < np; ++j) {
        params[j] = param_ptrs_[static_cast<std::size_t>(k.params[j])];
        jacs[j] = k.jac_param[j].data();
      }
      double* out = residuals + k.offset;
      std::fill(out, out + k.cols + 1, 0.0);
      if (!view->evaluateResidualBlock(static_cast<int>(bi), params, k.r.data(),
                                       jacobian ? jacs : nullptr) ||
          !k.r.allFinite()) {
        out[0] = std::numeric_limits<double>::quiet_NaN();  // the trial point is rejected
        ok = false;
        continue;
      }
      if (!jacobian) {
        if (k.rows <= k.cols + 1) {
          for (int i = 0; i < k.rows; ++i) out[i] = k.r(i);
        } else {
          out[k.cols] = k.r.norm();
        }
        continue;
      }
      int col = 0;
      for (std::size_t j = 0; j < np; ++j) {
        const auto& jp = k.jac_param[j];
        for (int c = 0; c < jp.cols(); ++c, ++col) {
          if (outside_[static_cast<std::size_t>(k.columns[static_cast<std::size_t>(col)])])
            k.jac.col(col).setZero();
          else
            k.jac.col(col) = jp.col(c);
        }
      }
      auto put = [&](int row, int c, double v) {
        jacobian[static_cast<std::size_t>(k.columns[static_cast<std::size_t>(c)]) *
                     static_cast<std::size_t>(num_residuals_) +
                 static_cast<std::size_t>(k.offset + row)] = v;
      };
      if (k.rows <= k.cols + 1) {
        for (int i = 0; i < k.rows; ++i) {
          out[i] = k.r(i);
          for (int c = 0; c < k.cols; ++c) put(i, c, k.jac(i, c));
        }
        continue;
      }
      // J^T J = R^T R with R = D^1/2 L^T P (A = P^T L D L^T P), R^T t = J^T r.
      // Coefficient-wise products: a few columns, where Eigen's blocked GEMM costs more.
      k.a.noalias() = k.jac.transpose().lazyProduct(k.jac);
      k.g.noalias() = k.jac.transpose().lazyProduct(k.r);
      k.ldlt.compute(k.a);
      const Eigen::VectorXd& d = k.ldlt.vectorD();
      const double dmax = std::max(d.maxCoeff(), 0.0);
      k.perm.setIdentity();
      k.perm = k.ldlt.transpositionsP() * k.perm;
      k.root.noalias() = k.ldlt.matrixU() * k.perm;
      k.y = k.ldlt.transpositionsP() * k.g;
      k.ldlt.matrixL().solveInPlace(k.y);
      double tt = 0.0;
      for (int i = 0; i < k.cols; ++i) {
        const double di = d(i) > 1e-14 * dmax ? std::sqrt(d(i)) : 0.0;
        k.root.row(i) *= di;
        k.t(i) = di > 0.0 ? k.y(i) / di : 0.0;
        tt += k.t(i) * k.t(i);
      }
      for (int i = 0; i < k.cols; ++i) {
        out[i] = k.t(i);
        for (int c = 0; c < k.cols; ++c) put(i, c, k.root(i, c));
      }
      out[k.cols] = std::sqrt(std::max(0.0, k.r.squaredNorm() - tt));
    }
    return ok;
  }

  LeastSquaresView* view = nullptr;
  const std::vector<double>* lower = nullptr;
  const std::vector<double>* upper = nullptr;
  const std::vector<char>* held = nullptr;
  bool zero_held = true;

 private:
  int n_ = 0, num_residuals_ = 0;
  std::vector<int> start_, size_;
  mutable std::vector<Block> blocks_;
  mutable std::vector<double> xp_;
  mutable std::vector<char> outside_;
  mutable std::vector<const double*> param_ptrs_;
};

const char* toString(ceres::TinySolver<TinyFunction>::Status s) {
  using S = ceres::TinySolver<TinyFunction>;
  switch (s) {
    case S::GRADIENT_TOO_SMALL:
      return "GRADIENT_TOO_SMALL";
    case S::RELATIVE_STEP_SIZE_TOO_SMALL:
      return "RELATIVE_STEP_SIZE_TOO_SMALL";
    case S::COST_TOO_SMALL:
      return "COST_TOO_SMALL";
    case S::HIT_MAX_ITERATIONS:
      return "HIT_MAX_ITERATIONS";
    case S::COST_CHANGE_TOO_SMALL:
      return "COST_CHANGE_TOO_SMALL";
  }
  return "unknown";
}

}  // namespace

struct CeresSolver::Impl {
  /// A ceres::Problem over x for one layout; its cost functions evaluate the current view.
  struct Layout {
    LeastSquaresView* view = nullptr;
    /// Variables held at their bound (active set): their Jacobian columns are zeroed, so the
    /// LM step of the free variables is the step of the problem with those fixed.
    const std::vector<char>* held = nullptr;
    bool zero_held = false;
    std::vector<int> block_start, block_size;  ///< per parameter block
    std::vector<double> x;                     ///< the parameter blocks' memory, the whole x
    std::unique_ptr<ceres::Problem> problem;
    std::vector<int> block_of;  ///< variable -> parameter block
    TinyFunction tiny;          ///< the same layout for TinySolver
    std::unique_ptr<ceres::TinySolver<TinyFunction>> tiny_solver;
  };

  /// One residual block of the current view (the view changes with every solve; the
  /// cost functions of a reused Problem read it through the layout).
  class BlockCost final : public ceres::CostFunction {
   public:
    BlockCost(const Layout* layout, int block, int residuals, const std::vector<int>& params,
              const std::vector<int>& sizes)
        : layout_(layout), block_(block), params_(params) {
      set_num_residuals(residuals);
      for (int s : sizes) mutable_parameter_block_sizes()->push_back(s);
    }
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override {
      if (!layout_->view->evaluateResidualBlock(block_, parameters, residuals, jacobians))
        return false;
      if (!jacobians || !layout_->zero_held) return true;
      const std::vector<char>& held = *layout_->held;
      const int m = num_residuals();
      for (std::size_t j = 0; j < params_.size(); ++j) {
        if (!jacobians[j]) continue;
        const int start = layout_->block_start[static_cast<std::size_t>(params_[j])];
        const int size = layout_->block_size[static_cast<std::size_t>(params_[j])];
        for (int c = 0; c < size; ++c) {
          if (!held[static_cast<std::size_t>(start + c)]) continue;
          for (int r = 0; r < m; ++r) jacobians[j][r * size + c] = 0.0;
        }
      }
      return true;
    }

   private:
    const Layout* layout_;
    int block_;
    std::vector<int> params_;
  };

  /// The layout key: variables, then per parameter block (start, size), then per residual
  /// block its size and parameter blocks.
  static std::vector<int> signature(const Nlp& nlp, const LeastSquaresView& v) {
    std::vector<int> s{nlp.numVariables(), v.numParameterBlocks(), v.numResidualBlocks()};
    for (int i = 0; i < v.numParameterBlocks(); ++i) {
      s.push_back(v.parameterBlockStart(i));
      s.push_back(v.parameterBlockSize(i));
    }
    for (int b = 0; b < v.numResidualBlocks(); ++b) {
      s.push_back(v.residualBlockSize(b));
      const std::vector<int> p = v.residualBlockParameters(b);
      s.push_back(static_cast<int>(p.size()));
      s.insert(s.end(), p.begin(), p.end());
    }
    return s;
  }

  Layout& layout(const Nlp& nlp, LeastSquaresView& v) {
    std::vector<int> key = signature(nlp, v);
    auto it = layouts.find(key);
    if (it != layouts.end()) return it->second;
    if (layouts.size() >= kMaxLayouts) layouts.clear();
    Layout& l = layouts[std::move(key)];
    l.x.assign(static_cast<std::size_t>(nlp.numVariables()), 0.0);
    l.block_of.assign(l.x.size(), -1);
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    l.problem = std::make_unique<ceres::Problem>(po);
    std::vector<double*> blocks;
    for (int i = 0; i < v.numParameterBlocks(); ++i) {
      l.block_start.push_back(v.parameterBlockStart(i));
      l.block_size.push_back(v.parameterBlockSize(i));
      double* p = l.x.data() + v.parameterBlockStart(i);
      blocks.push_back(p);
      l.problem->AddParameterBlock(p, v.parameterBlockSize(i));
      for (int j = 0; j < v.parameterBlockSize(i); ++j)
        l.block_of[static_cast<std::size_t>(v.parameterBlockStart(i) + j)] = i;
    }
    for (int b = 0; b < v.numResidualBlocks(); ++b) {
      const std::vector<int> p = v.residualBlockParameters(b);
      std::vector<int> sizes;
      std::vector<double*> ptrs;
      for (int i : p) {
        sizes.push_back(v.parameterBlockSize(i));
        ptrs.push_back(blocks[static_cast<std::size_t>(i)]);
      }
      l.problem->AddResidualBlock(new BlockCost(&l, b, v.residualBlockSize(b), p, sizes), nullptr,
                                  ptrs);
    }
    l.tiny.setup(nlp.numVariables(), v);
    l.tiny_solver = std::make_unique<ceres::TinySolver<TinyFunction>>();
    return l;
  }

  std::map<std::vector<int>, Layout> layouts;
  std::vector<double> lower, upper, gradient;
  Eigen::VectorXd tiny_x, tiny_r;
  Eigen::MatrixXd tiny_j;
  std::vector<char> held, fixed;
  ceres::Solver::Options options;
};

CeresSolver::CeresSolver(const CeresOptions& options) : options_(options), impl_(new Impl) {
  options_.validate();
  // Ceres reports through glog; a failed solve is our status, never a line on stderr.
  FLAGS_minloglevel = std::max(FLAGS_minloglevel, 3);
  ceres::Solver::Options& o = impl_->options;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = options_.linear_solver == "dense-qr" ? ceres::DENSE_QR
                         : options_.linear_solver == "sparse-normal-cholesky"
                             ? ceres::SPARSE_NORMAL_CHOLESKY
                             : ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = options_.max_iterations;
  o.function_tolerance = options_.function_tolerance;
  o.gradient_tolerance = options_.gradient_tolerance;
  o.parameter_tolerance = options_.parameter_tolerance;
  if (options_.budget_ms > 0.0) o.max_solver_time_in_seconds = 1e-3 * options_.budget_ms;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("ceres options: " + error);
}

CeresSolver::~CeresSolver() = default;

SolveResult CeresSolver::solve(Nlp& nlp) {
  SolveResult result;
  const auto start = Clock::now();
  auto finish = [&]() {
    result.wall_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    return result;
  };
  LeastSquaresView* view = nlp.leastSquares();
  if (!view || nlp.numConstraints() != 0) {
    result.status = SolveStatus::kFailed;
    result.status_text = "no least-squares view";
    return finish();
  }
  Impl::Layout& l = impl_->layout(nlp, *view);
  l.view = view;
  const int n = nlp.numVariables();
  impl_->lower.resize(static_cast<std::size_t>(n));
  impl_->upper.resize(static_cast<std::size_t>(n));
  nlp.bounds(impl_->lower.data(), impl_->upper.data(), nullptr, nullptr);
  nlp.startingPoint(l.x.data());
  constexpr double kInf = std::numeric_limits<double>::max();
  // A variable with lo = hi (a frozen or known parameter) is fixed: Ceres refuses such bounds,
  // so it is unbounded for Ceres, starts at lo and is held there for good (see below).
  impl_->fixed.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const int b = l.block_of[u];
    double* block = l.x.data() + view->parameterBlockStart(b);
    const int j = i - view->parameterBlockStart(b);
    const double lo = impl_->lower[u] > -kNoBound ? impl_->lower[u] : -kInf;
    const double hi = impl_->upper[u] < kNoBound ? impl_->upper[u] : kInf;
    impl_->lower[u] = lo, impl_->upper[u] = hi;
    impl_->fixed[u] = lo >= hi;
    l.problem->SetParameterLowerBound(block, j, impl_->fixed[u] ? -kInf : lo);
    l.problem->SetParameterUpperBound(block, j, impl_->fixed[u] ? kInf : hi);
    l.x[u] = impl_->fixed[u] ? lo : std::clamp(std::isfinite(l.x[u]) ? l.x[u] : 0.0, lo, hi);
  }
  if (options_.minimizer == "tiny") {
    solveTiny(nlp, &l, start, &result);
    l.view = nullptr;
    return finish();
  }
  // Active set: Ceres projects each LM step onto the box, which stops short of the optimum
  // when an active bound couples with free variables (the step of the free ones assumes the
  // bounded one moves). So after a converged solve every variable at a bound whose gradient
  // points out of the box is held there (its Jacobian columns zeroed) and the free ones are
  // solved again; a held one whose gradient turns inward is released. At most kRounds solves.
  constexpr int kRounds = 4;
  impl_->held = impl_->fixed;
  l.held = &impl_->held;
  l.zero_held = true;
  ceres::Solver::Summary summary;
  ceres::Solver::Options options = impl_->options;
  bool timed_out = false, converged = false;
  for (int round = 0; round < kRounds; ++round) {
    if (options_.budget_ms > 0.0) {
      const double left_ms =
          options_.budget_ms -
          std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      if (left_ms <= 0.0) {
        timed_out = true;
        break;
      }
      options.max_solver_time_in_seconds = 1e-3 * left_ms;
    }
    ceres::Solve(options, l.problem.get(), &summary);
    result.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    converged = summary.termination_type == ceres::CONVERGENCE;
    if (!converged) {
      timed_out = summary.termination_type == ceres::NO_CONVERGENCE && options_.budget_ms > 0.0 &&
                  summary.message.find("time") != std::string::npos;
      break;
    }
    bool any_at_bound = false;
    for (int i = 0; i < n && !any_at_bound; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (impl_->fixed[u]) continue;
      any_at_bound = l.x[u] <= impl_->lower[u] || l.x[u] >= impl_->upper[u] || impl_->held[u];
    }
    if (!any_at_bound) break;
    // The true gradient (columns not zeroed), in the order of the parameter blocks = x.
    l.zero_held = false;
    double cost = 0.0;
    const bool ok = l.problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr,
                                        &impl_->gradient, nullptr);
    l.zero_held = true;
    if (!ok || impl_->gradient.size() != static_cast<std::size_t>(n)) break;
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (impl_->fixed[u]) continue;
      const double g = impl_->gradient[u];
      const bool hold =
          (l.x[u] <= impl_->lower[u] && g > 0.0) || (l.x[u] >= impl_->upper[u] && g < 0.0);
      if (hold != static_cast<bool>(impl_->held[u])) {
        impl_->held[u] = hold;
        changed = true;
      }
    }
    if (!changed) break;
  }
  l.view = nullptr;
  result.x = l.x;
  result.objective = summary.final_cost;
  result.status_text = ceres::TerminationTypeToString(summary.termination_type);
  const bool finite =
      std::all_of(result.x.begin(), result.x.end(), [](double v) { return std::isfinite(v); });
  if (timed_out) {
    result.status = SolveStatus::kTimeout;
    result.status_text = "max_solver_time_reached";
  } else if (converged) {
    result.status = finite ? SolveStatus::kSolved : SolveStatus::kNonFinite;
  } else {
    result.status = SolveStatus::kFailed;
    if (summary.termination_type == ceres::FAILURE && !summary.message.empty())
      result.status_text += ": " + summary.message;  // e.g. an evaluation that failed
  }
  return finish();
}

void CeresSolver::solveTiny(Nlp& nlp, void* layout, std::chrono::steady_clock::time_point start,
                            SolveResult* result) {
  Impl::Layout& l = *static_cast<Impl::Layout*>(layout);
  const int n = nlp.numVariables();
  TinyFunction& fn = l.tiny;
  fn.view = l.view;
  fn.lower = &impl_->lower;
  fn.upper = &impl_->upper;
  fn.held = &impl_->held;
  ceres::TinySolver<TinyFunction>& solver = *l.tiny_solver;
  Eigen::VectorXd& x = impl_->tiny_x;
  Eigen::VectorXd& r = impl_->tiny_r;
  x = Eigen::Map<const Eigen::VectorXd>(l.x.data(), n);
  r.resize(fn.NumResiduals());
  impl_->held = impl_->fixed;
  constexpr int kRounds = 4;
  bool converged = false, timed_out = false, finite = true;
  double cost = 0.0;
  ceres::TinySolver<TinyFunction>::Status status =
      ceres::TinySolver<TinyFunction>::HIT_MAX_ITERATIONS;
  auto elapsed_ms = [&]() {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  for (int round = 0; round < kRounds; ++round) {
    if (options_.budget_ms > 0.0 && elapsed_ms() >= options_.budget_ms) {
      timed_out = true;
      break;
    }
    fn.zero_held = true;
    // TinySolver's function_tolerance is on 2 (cost - new cost): relative to this start's.
    finite = fn(x.data(), r.data(), nullptr);
    const double cost0 = 0.5 * r.squaredNorm();
    if (!finite || !std::isfinite(cost0)) {
      finite = false;
      break;
    }
    solver.options.max_num_iterations = options_.max_iterations + 1;  // its count starts at 1
    solver.options.gradient_tolerance = options_.gradient_tolerance;
    solver.options.parameter_tolerance = options_.parameter_tolerance;
    solver.options.function_tolerance = 2.0 * options_.function_tolerance * cost0;
    const auto& summary = solver.Solve(fn, &x);
    result->iterations += std::max(summary.iterations, 0);
    status = summary.status;
    for (int i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      x(i) = std::min(std::max(x(i), impl_->lower[u]), impl_->upper[u]);
    }
    converged = status != ceres::TinySolver<TinyFunction>::HIT_MAX_ITERATIONS;
    if (!converged) break;
    bool any_at_bound = false;
    for (int i = 0; i < n && !any_at_bound; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (impl_->fixed[u]) continue;
      any_at_bound = x(i) <= impl_->lower[u] || x(i) >= impl_->upper[u] || impl_->held[u];
    }
    if (!any_at_bound) break;
    // The true gradient (held columns not zeroed): J^T r of the compressed rows.
    fn.zero_held = false;
    impl_->tiny_j.resize(fn.NumResiduals(), n);
    if (!fn(x.data(), r.data(), impl_->tiny_j.data())) break;
    const Eigen::VectorXd g = impl_->tiny_j.transpose() * r;
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (impl_->fixed[u]) continue;
      const bool hold =
          (x(i) <= impl_->lower[u] && g(i) > 0.0) || (x(i) >= impl_->upper[u] && g(i) < 0.0);
      if (hold != static_cast<bool>(impl_->held[u])) {
        impl_->held[u] = hold;
        changed = true;
      }
    }
    if (!changed) break;
  }
  fn.zero_held = true;
  if (finite) {
    finite = fn(x.data(), r.data(), nullptr);  // the linearisation of x is cached in the view
    cost = 0.5 * r.squaredNorm();
  }
  result->x.assign(x.data(), x.data() + n);
  result->objective = cost;
  result->status_text = toString(status);
  if (options_.budget_ms > 0.0 && !timed_out) timed_out = elapsed_ms() > options_.budget_ms;
  if (timed_out) {
    result->status = SolveStatus::kTimeout;
    result->status_text = "max_solver_time_reached";
  } else if (!finite || !std::isfinite(cost)) {
    result->status = SolveStatus::kFailed;
    result->status_text += ": non-finite residuals";
  } else if (converged) {
    const bool all_finite =
        std::all_of(result->x.begin(), result->x.end(), [](double v) { return std::isfinite(v); });
    result->status = all_finite ? SolveStatus::kSolved : SolveStatus::kNonFinite;
  } else {
    result->status = SolveStatus::kFailed;
  }
}

std::unique_ptr<NlpSolver> makeNlpSolver(NlpBackend backend, const IpoptOptions& ipopt,
                                         const CeresOptions& ceres) {
  if (backend == NlpBackend::kCeres) return std::make_unique<CeresSolver>(ceres);
  return std::make_unique<IpoptSolver>(ipopt);
}

}  // namespace motomu::mhe
