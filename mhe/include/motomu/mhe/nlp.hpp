#pragma once
/// @file nlp.hpp
/// A solver-independent nonlinear program, the solver interface, and the Ipopt solver that
/// implements it.
///
///   min_x f(x)   s.t.   g_l <= g(x) <= g_u,   x_l <= x <= x_u
///
/// `Nlp` is what the MHE (and the tests' tiny NLPs) implement; `IpoptSolver` owns the Ipopt
/// application and wraps an `Nlp` in a thin `Ipopt::TNLP` adapter (mhe/src/ipopt_solver.cpp)
/// that only delegates. No Ipopt header is included here (pimpl): Ipopt is linked PRIVATE.
/// Sparse matrices are given as triplets (row, col) with 0-based indices; the Hessian of the
/// Lagrangian  sigma_f grad^2 f + sum_j lambda_j grad^2 g_j  as its lower triangle (row >= col).

#include <memory>
#include <string>
#include <vector>

namespace motomu::mhe {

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

const char* toString(SolveStatus s);

}  // namespace motomu::mhe
