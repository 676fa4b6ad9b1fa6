/// @file ceres_solver.cpp
/// CeresSolver: the Nlp's LeastSquaresView as a ceres::Problem (built once per layout and
/// reused), solved by Levenberg-Marquardt with the NLP's bounds. All Ceres headers stay here.

#include <ceres/ceres.h>
#include <glog/logging.h>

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
}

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
    return l;
  }

  std::map<std::vector<int>, Layout> layouts;
  std::vector<double> lower, upper, gradient;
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

std::unique_ptr<NlpSolver> makeNlpSolver(NlpBackend backend, const IpoptOptions& ipopt,
                                         const CeresOptions& ceres) {
  if (backend == NlpBackend::kCeres) return std::make_unique<CeresSolver>(ceres);
  return std::make_unique<IpoptSolver>(ipopt);
}

}  // namespace motomu::mhe
