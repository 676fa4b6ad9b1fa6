#pragma once
/// @file nlp.hpp
/// A solver-independent nonlinear program, the solver interface, and the two solvers that
/// implement it: Ipopt and (on the program's least-squares view) Ceres.
///
///   min_x f(x)   s.t.   g_l <= g(x) <= g_u,   x_l <= x <= x_u
///
/// `Nlp` is what the MHE (and the tests' tiny NLPs) implement; `IpoptSolver` owns the Ipopt
/// application and wraps an `Nlp` in a thin `Ipopt::TNLP` adapter (mhe/src/ipopt_solver.cpp)
/// that only delegates; `CeresSolver` solves its LeastSquaresView (mhe/src/ceres_solver.cpp).
/// No Ipopt or Ceres header is included here (pimpl): both are linked PRIVATE.
/// Sparse matrices are given as triplets (row, col) with 0-based indices; the Hessian of the
/// Lagrangian  sigma_f grad^2 f + sum_j lambda_j grad^2 g_j  as its lower triangle (row >= col).

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace motomu::mhe {

class LeastSquaresView;

/// Value used for "no bound" (Ipopt's nlp_lower/upper_bound_inf default is +-1e19).
inline constexpr double kNoBound = 1e20;

/// Solver-independent NLP. Every evaluation gets `new_x`: false means x is the same as in the
/// previous call of any evaluation, so cached quantities may be reused.
class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int numVariables() const = 0;
  virtual int numConstraints() const = 0;
  virtual int numJacobianNonzeros() const = 0;
  virtual int numHessianNonzeros() const = 0;
  virtual void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const = 0;
  virtual void startingPoint(double* x) const = 0;
  /// Bound multipliers z_L, z_U (>= 0) and constraint multipliers lambda for a dual warm
  /// start. Return false when none are available (the solver then refuses a dual warm start).
  virtual bool startingMultipliers(double* z_l, double* z_u, double* lambda) const {
    (void)z_l, (void)z_u, (void)lambda;
    return false;
  }
  virtual bool objective(const double* x, bool new_x, double* f) = 0;
  virtual bool gradient(const double* x, bool new_x, double* grad) = 0;
  virtual bool constraints(const double* x, bool new_x, double* g) = 0;
  /// Sparsity (values == nullptr: fill rows/cols) or values (rows/cols == nullptr).
  virtual bool jacobian(const double* x, bool new_x, int* rows, int* cols, double* values) = 0;
  /// Lower triangle of sigma_f grad^2 f + sum lambda_j grad^2 g_j; x/lambda null for structure.
  virtual bool hessian(const double* x, bool new_x, double sigma_f, const double* lambda, int* rows,
                       int* cols, double* values) = 0;
  /// The NLP's cost as a sum of squares (a least-squares solver needs it), or nullptr when the
  /// NLP is not one (then only the general solvers apply).
  virtual LeastSquaresView* leastSquares() { return nullptr; }
};

/// A bound-constrained NLP without constraints whose cost is a sum of squares over residual
/// blocks, each depending on a few parameter blocks (disjoint ranges of x covering it):
///
///   f(x) = 1/2 sum_b |r_b(x_{S_b})|^2
///
/// Robust losses are already inside r_b (see RobustLoss::root), so this sum is f exactly.
class LeastSquaresView {
 public:
  virtual ~LeastSquaresView() = default;
  virtual int numParameterBlocks() const = 0;
  /// First index in x and size (> 0) of parameter block i.
  virtual int parameterBlockStart(int i) const = 0;
  virtual int parameterBlockSize(int i) const = 0;
  virtual int numResidualBlocks() const = 0;
  /// Number of residuals of block b (> 0).
  virtual int residualBlockSize(int b) const = 0;
  /// The parameter blocks residual block b depends on, in the order of its evaluation.
  virtual std::vector<int> residualBlockParameters(int b) const = 0;
  /// r_b at the values of its parameter blocks (`parameters[j]`: block j of
  /// residualBlockParameters(b)); when `jacobians` is not null and jacobians[j] is not null,
  /// dr_b/dx_j there, row-major (residualBlockSize(b) x parameterBlockSize). False when
  /// something is not finite.
  virtual bool evaluateResidualBlock(int b, const double* const* parameters, double* residuals,
                                     double** jacobians) = 0;
};

/// How a solve ended (the solver's own status text goes to SolveResult::status_text).
enum class SolveStatus {
  kSolved,     ///< Solve_Succeeded or Solved_To_Acceptable_Level
  kTimeout,    ///< our wall-clock budget stopped it (User_Requested_Stop from the callback)
  kFailed,     ///< any other Ipopt status
  kNonFinite,  ///< solved, but the solution contains non-finite values
};

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  std::string status_text;  ///< Ipopt's status name, e.g. "Solve_Succeeded"
  int iterations = 0;
  double objective = 0.0;
  std::vector<double> x, z_l, z_u, lambda;  ///< primal and dual solution (also on failure)
  double wall_us = 0.0;                     ///< wall time of the solve, microseconds
};

/// Ipopt options this project uses (names as in the Ipopt manual).
struct IpoptOptions {
  double tol = 1e-6;
  double acceptable_tol = 1e-4;
  int acceptable_iter = 3;
  int max_iter = 30;
  double mu_init = 1e-1;
  std::string mu_strategy = "monotone";  ///< monotone | adaptive
  bool warm_start_init_point = false;    ///< use the NLP's starting multipliers
  double warm_start_bound_push = 1e-9;
  double warm_start_mult_bound_push = 1e-9;
  double bound_push = 1e-2;
  /// Initial bound multipliers without a dual warm start: "constant" (Ipopt's default, z = 1,
  /// which leaves a complementarity error of the order of the slacks for the first
  /// iterations) or "mu-based" (z = mu_init / slack).
  std::string bound_mult_init_method = "constant";
  /// Wall-clock budget per solve in ms, checked in Ipopt's intermediate callback (returning
  /// false there stops Ipopt with User_Requested_Stop). <= 0: no budget.
  double budget_ms = 0.0;
  /// Reuse Ipopt's algorithm objects via ReOptimizeTNLP when the NLP has the same shape as
  /// the previous one (Ipopt 3.11: max_cpu_time then accumulates, so it is never used here).
  bool reoptimize = false;
  /// MUMPS workspace head-room in percent (Ipopt's default 1000 allocates and page-faults
  /// ~10x the needed memory on every solve).
  int mumps_mem_percent = 1000;
  /// Ipopt's `print_level` (0 = silent). The banner is always suppressed (`sb yes`).
  int print_level = 0;
  /// Ipopt's `nlp_scaling_method`: "gradient-based" (Ipopt's default: the objective scaled by
  /// 100 / its largest initial gradient entry, so that tol depends on the starting point) or
  /// "none" (tol is on the NLP's own gradient).
  std::string nlp_scaling_method = "gradient-based";
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Which solver the MHE's windows go to.
enum class NlpBackend {
  kIpopt,  ///< IpoptSolver (interior point, MUMPS): any Nlp
  kCeres,  ///< CeresSolver (Levenberg-Marquardt with bounds): Nlps with a LeastSquaresView
};

/// Ceres Solver options this project uses (names as in ceres::Solver::Options).
struct CeresOptions {
  int max_iterations = 30;            ///< max_num_iterations
  double function_tolerance = 1e-6;   ///< |delta cost| / cost below this: converged
  double gradient_tolerance = 1e-10;  ///< max |projected gradient| below this: converged
  double parameter_tolerance = 1e-8;  ///< |delta x| / (|x| + tol) below this: converged
  /// Linear solver of the LM step: "dense-qr", "dense-normal-cholesky" or
  /// "sparse-normal-cholesky" (Ceres' sparse Cholesky of J^T J: for long windows).
  std::string linear_solver = "dense-normal-cholesky";
  /// Wall-clock budget per solve in ms (max_solver_time_in_seconds); <= 0: no budget.
  double budget_ms = 0.0;
  /// "trust-region": ceres::Solve (Levenberg-Marquardt on the ceres::Problem, bounds as
  /// parameter bounds); "tiny": ceres::TinySolver (dense Levenberg-Marquardt without
  /// preprocessing) on the residual blocks compressed to their normal equations, bounds by
  /// projection and the same active set (see CeresSolver).
  std::string minimizer = "trust-region";
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// A solver of an Nlp: what the moving horizon talks to (IpoptSolver is one implementation).
class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  /// Solves `nlp` from its starting point (and its multipliers, if the solver warm-starts
  /// duals). Never throws for a failed solve: the status says how it ended.
  virtual SolveResult solve(Nlp& nlp) = 0;
};

/// One Ipopt application, reused for every solve (options applied once). Not thread-safe
/// (neither is MUMPS): one solver per thread of control, parallelise across processes.
class IpoptSolver final : public NlpSolver {
 public:
  explicit IpoptSolver(const IpoptOptions& options = {});
  ~IpoptSolver() override;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  /// Solves `nlp` from its starting point (and multipliers when warm_start_init_point).
  SolveResult solve(Nlp& nlp) override;
  const IpoptOptions& options() const { return options_; }

 private:
  struct Impl;
  IpoptOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Ceres Solver's Levenberg-Marquardt (trust region, CeresOptions' linear solver) with the NLP's
/// bounds as Ceres parameter bounds, on the NLP's LeastSquaresView. The ceres::Problem is
/// built once per layout (residual block sizes and their parameter blocks) and reused by
/// every later solve with the same layout. Statuses: CONVERGENCE -> kSolved, the budget
/// reached -> kTimeout, anything else (incl. max_iterations reached) -> kFailed, a
/// non-finite solution -> kNonFinite. No duals (SolveResult::z_l/z_u stay empty). No Ceres
/// header is included here (pimpl): Ceres is linked PRIVATE.
///
/// With CeresOptions::minimizer "tiny", ceres::TinySolver instead, on every residual block
/// b (Jacobian J_b on its c_b variables, residual r_b) compressed to c_b + 1 rows with the
/// same cost, gradient and Gauss-Newton Hessian:
///   J_b^T J_b = R^T R (pivoted LDL^T),  R^T t = J_b^T r_b,  rows [t ; sqrt(|r_b|^2 - |t|^2)],
///   Jacobian rows [R ; 0]
/// (a block with at most c_b + 1 rows is copied), so TinySolver's dense normal equations have
/// sum_b (c_b + 1) rows. Bounds: the residuals are evaluated at the projection of x onto the
/// box, the Jacobian columns of a variable outside it zeroed; the solution is projected and
/// the active set of the trust-region path is applied. TinySolver's iterations are
/// bounded by max_iterations; the budget is checked between the active-set rounds and after
/// the solve (an expired budget is kTimeout). Its statuses COST_CHANGE_TOO_SMALL,
/// GRADIENT_TOO_SMALL and RELATIVE_STEP_SIZE_TOO_SMALL -> kSolved, HIT_MAX_ITERATIONS ->
/// kFailed. function_tolerance is relative to the start's cost, as Ceres'.
class CeresSolver final : public NlpSolver {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit CeresSolver(const CeresOptions& options = {});
  ~CeresSolver() override;
  CeresSolver(const CeresSolver&) = delete;
  CeresSolver& operator=(const CeresSolver&) = delete;

  /// Solves `nlp` from its starting point (clamped into the bounds). A failed solve (status
  /// kFailed, text "no least-squares view") when nlp.leastSquares() is null.
  SolveResult solve(Nlp& nlp) override;
  const CeresOptions& options() const { return options_; }

 private:
  struct Impl;
  /// The "tiny" minimizer on `layout` (an Impl::Layout) from its start point.
  void solveTiny(Nlp& nlp, void* layout, std::chrono::steady_clock::time_point start,
                 SolveResult* result);
  CeresOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// The solver of `backend` with its options.
std::unique_ptr<NlpSolver> makeNlpSolver(NlpBackend backend, const IpoptOptions& ipopt,
                                         const CeresOptions& ceres);

const char* toString(SolveStatus s);

}  // namespace motomu::mhe
