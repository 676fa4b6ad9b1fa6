/// @file ipopt_solver.cpp
/// The thin Ipopt::TNLP adapter (it only delegates to motomu::mhe::Nlp) and the IpoptSolver
/// that owns one Ipopt application. All Ipopt headers stay in this file.

// Ipopt 3.11's headers are not -Wextra clean; keep our own warnings meaningful.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "motomu/mhe/nlp.hpp"

namespace motomu::mhe {

namespace {

using Clock = std::chrono::steady_clock;

const char* applicationStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

/// Delegates every TNLP call to an Nlp; records the solution and enforces the wall-clock
/// budget in intermediate_callback. Nothing else.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  /// Points the adapter at the NLP of the next solve (the adapter itself may be reused for
  /// ReOptimizeTNLP, which requires the same TNLP object).
  void bind(Nlp* nlp, bool warm_duals, Clock::time_point deadline, bool has_deadline,
            SolveResult* result) {
    nlp_ = nlp;
    warm_duals_ = warm_duals;
    deadline_ = deadline;
    has_deadline_ = has_deadline;
    result_ = result;
    timed_out_ = false;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_->numVariables();
    m = nlp_->numConstraints();
    nnz_jac_g = nlp_->numJacobianNonzeros();
    nnz_h_lag = nlp_->numHessianNonzeros();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    nlp_->bounds(x_l, x_u, g_l, g_u);
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) nlp_->startingPoint(x);
    if (init_z || init_lambda) {
      if (!warm_duals_) return false;
      return nlp_->startingMultipliers(z_l, z_u, lambda);
    }
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    return nlp_->objective(x, new_x, &f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override {
    return nlp_->gradient(x, new_x, grad);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index,
              Ipopt::Number* g) override {
    return nlp_->constraints(x, new_x, g);
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    return nlp_->jacobian(x, new_x, rows, cols, values);
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index, const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    return nlp_->hessian(x, new_x, obj_factor, lambda, rows, cols, values);
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_l, const Ipopt::Number* z_u, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_->x.assign(x, x + n);
    result_->z_l.assign(z_l, z_l + n);
    result_->z_u.assign(z_u, z_u + n);
    result_->lambda.assign(lambda, lambda + m);
    result_->objective = obj_value;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    result_->iterations = iter;
    if (has_deadline_ && Clock::now() > deadline_) {
      timed_out_ = true;
      return false;
    }
    return true;
  }
  bool timedOut() const { return timed_out_; }

 private:
  Nlp* nlp_ = nullptr;
  bool warm_duals_ = false;
  Clock::time_point deadline_;
  bool has_deadline_ = false;
  SolveResult* result_ = nullptr;
  bool timed_out_ = false;
};

}  // namespace

void IpoptOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ipopt option ") + name + " must be > 0");
  };
  positive(tol, "tol");
  positive(acceptable_tol, "acceptable_tol");
  positive(mu_init, "mu_init");
  positive(warm_start_bound_push, "warm_start_bound_push");
  positive(warm_start_mult_bound_push, "warm_start_mult_bound_push");
  positive(bound_push, "bound_push");
  if (acceptable_tol < tol)
    throw std::invalid_argument("ipopt option acceptable_tol must be >= tol");
  if (acceptable_iter < 0) throw std::invalid_argument("ipopt option acceptable_iter < 0");
  if (max_iter < 1) throw std::invalid_argument("ipopt option max_iter must be >= 1");
  if (mu_strategy != "monotone" && mu_strategy != "adaptive")
    throw std::invalid_argument("ipopt option mu_strategy must be monotone or adaptive");
  if (!std::isfinite(budget_ms)) throw std::invalid_argument("budget_ms must be finite");
  if (bound_mult_init_method != "constant" && bound_mult_init_method != "mu-based")
    throw std::invalid_argument("ipopt option bound_mult_init_method must be constant or mu-based");
  if (mumps_mem_percent < 0) throw std::invalid_argument("ipopt option mumps_mem_percent < 0");
  if (nlp_scaling_method != "gradient-based" && nlp_scaling_method != "none")
    throw std::invalid_argument("ipopt option nlp_scaling_method must be gradient-based or none");
  if (print_level < 0 || print_level > 12)
    throw std::invalid_argument("ipopt option print_level must be in [0, 12]");
}

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<TnlpAdapter> adapter;  ///< of the last solve (for ReOptimizeTNLP)
  int n = -1, m = -1, nnz_jac = -1, nnz_h = -1;
};

IpoptSolver::IpoptSolver(const IpoptOptions& options) : options_(options), impl_(new Impl) {
  options_.validate();
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("print_level", options_.print_level);
  o.SetNumericValue("tol", options_.tol);
  o.SetNumericValue("acceptable_tol", options_.acceptable_tol);
  o.SetIntegerValue("acceptable_iter", options_.acceptable_iter);
  o.SetIntegerValue("max_iter", options_.max_iter);
  o.SetNumericValue("mu_init", options_.mu_init);
  o.SetStringValue("mu_strategy", options_.mu_strategy);
  o.SetStringValue("warm_start_init_point", options_.warm_start_init_point ? "yes" : "no");
  o.SetNumericValue("warm_start_bound_push", options_.warm_start_bound_push);
  o.SetNumericValue("warm_start_mult_bound_push", options_.warm_start_mult_bound_push);
  o.SetNumericValue("bound_push", options_.bound_push);
  o.SetIntegerValue("mumps_mem_percent", options_.mumps_mem_percent);
  o.SetStringValue("bound_mult_init_method", options_.bound_mult_init_method);
  o.SetStringValue("nlp_scaling_method", options_.nlp_scaling_method);
  // The NLPs supply an exact (or Gauss-Newton) Hessian; never let Ipopt fall back to BFGS.
  o.SetStringValue("hessian_approximation", "exact");
  // An empty options stream: never read a stray ipopt.opt from the working directory.
  std::istringstream no_options_file;
  const Ipopt::ApplicationReturnStatus st = impl_->app->Initialize(no_options_file);
  if (st != Ipopt::Solve_Succeeded)
    throw std::runtime_error(std::string("Ipopt initialisation failed: ") +
                             applicationStatusName(st));
}

IpoptSolver::~IpoptSolver() = default;

SolveResult IpoptSolver::solve(Nlp& nlp) {
  SolveResult result;
  const auto start = Clock::now();
  const bool has_deadline = options_.budget_ms > 0.0;
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double, std::milli>(has_deadline ? options_.budget_ms : 0));
  const bool same_shape = IsValid(impl_->adapter) && impl_->n == nlp.numVariables() &&
                          impl_->m == nlp.numConstraints() &&
                          impl_->nnz_jac == nlp.numJacobianNonzeros() &&
                          impl_->nnz_h == nlp.numHessianNonzeros();
  const bool reoptimize = options_.reoptimize && same_shape;
  if (!reoptimize) {
    impl_->adapter = new TnlpAdapter;
    impl_->n = nlp.numVariables();
    impl_->m = nlp.numConstraints();
    impl_->nnz_jac = nlp.numJacobianNonzeros();
    impl_->nnz_h = nlp.numHessianNonzeros();
  }
  Ipopt::SmartPtr<TnlpAdapter> tnlp = impl_->adapter;
  tnlp->bind(&nlp, options_.warm_start_init_point, deadline, has_deadline, &result);
  Ipopt::ApplicationReturnStatus st;
  try {
    const Ipopt::SmartPtr<Ipopt::TNLP> t(GetRawPtr(tnlp));
    st = reoptimize ? impl_->app->ReOptimizeTNLP(t) : impl_->app->OptimizeTNLP(t);
  } catch (const std::exception& e) {
    impl_->adapter = nullptr;
    result.status = SolveStatus::kFailed;
    result.status_text = std::string("exception: ") + e.what();
    result.wall_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    return result;
  }
  result.status_text = applicationStatusName(st);
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics(); IsValid(stats))
    result.iterations = stats->IterationCount();
  if (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) {
    const bool finite = !result.x.empty() && std::all_of(result.x.begin(), result.x.end(),
                                                         [](double v) { return std::isfinite(v); });
    result.status = finite ? SolveStatus::kSolved : SolveStatus::kNonFinite;
  } else if (st == Ipopt::User_Requested_Stop && tnlp->timedOut()) {
    result.status = SolveStatus::kTimeout;
  } else {
    result.status = SolveStatus::kFailed;
  }
  result.wall_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  return result;
}

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved:
      return "solved";
    case SolveStatus::kTimeout:
      return "timeout";
    case SolveStatus::kFailed:
      return "failed";
    case SolveStatus::kNonFinite:
      return "non-finite";
  }
  return "unknown";
}

}  // namespace motomu::mhe
