#pragma once
/// @file least_squares.hpp
/// Bounded robust nonlinear least squares: the problem interface, the loss functions and the
/// local and global solvers (Levenberg-Marquardt on the exact Jacobian; NLopt's gradient and
/// global algorithms through an adapter, NLopt linked PRIVATE).
///
///   minimise_x  F(x) = sum_i rho(r_i(x))   subject to  lower <= x <= upper,
///   rho(r) = r^2 / 2 (squared),  rho(r) = r^2/2 if |r| <= delta, delta (|r| - delta/2) else
///   (Huber).

#include <Eigen/Core>
#include <string>

#include "motomu/core/huber.hpp"

namespace motomu::identification {

/// r(x) in R^m and its Jacobian J = dr/dx (exact, e.g. by AD).
class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  virtual int parameterCount() const = 0;
  virtual int residualCount() const = 0;
  /// Fills r (size m) and, if `jacobian` is not null, J (m x n) at x.
  virtual void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residuals,
                        Eigen::MatrixXd* jacobian) const = 0;
};

enum class LossFunction { kSquared, kHuber };
const char* toString(LossFunction loss);

/// rho(r), psi(r) = rho'(r) and the IRLS weight psi(r)/r of a loss: the Huber loss of
/// core/huber.hpp with threshold delta, or the plain square r^2 / 2.
struct Loss {
  LossFunction function = LossFunction::kSquared;
  double delta = 1.0;  ///< Huber threshold (units of r), > 0
  /// The loss as a HuberLoss (threshold 0, the plain square, for kSquared).
  HuberLoss huber() const { return {function == LossFunction::kHuber ? delta : 0.0}; }
  double rho(double r) const { return huber().value(r); }
  double psi(double r) const { return huber().derivative(r); }
  double weight(double r) const { return huber().weight(r); }
  /// psi'(r): 1 for squared; 1 inside the Huber threshold, 0 outside.
  double psiDerivative(double r) const { return huber().secondDerivative(r); }
};

enum class LocalAlgorithm {
  kLevenbergMarquardt,  ///< own bounded LM (active set, Marquardt scaling) on J
  kSlsqp,               ///< NLopt LD_SLSQP on F with gradient J^T psi
  kLbfgs,               ///< NLopt LD_LBFGS
  kMma,                 ///< NLopt LD_MMA
};
enum class GlobalAlgorithm {
  kNone,
  kCrs2,  ///< NLopt GN_CRS2_LM (controlled random search, derivative-free)
  kMlsl,  ///< NLopt G_MLSL_LDS with LD_LBFGS local searches (low-discrepancy starts)
};
const char* toString(LocalAlgorithm a);
const char* toString(GlobalAlgorithm a);

struct LocalSolveOptions {
  LocalAlgorithm algorithm = LocalAlgorithm::kLevenbergMarquardt;
  Loss loss;
  int max_iterations = 200;  ///< LM iterations or NLopt evaluations / 10
  /// Stop when the step is below x_tolerance (|x| + x_tolerance) (relative, per component for
  /// NLopt) or the relative decrease of F below f_tolerance.
  double x_tolerance = 1e-10;
  double f_tolerance = 1e-14;
};

struct GlobalSolveOptions {
  GlobalAlgorithm algorithm = GlobalAlgorithm::kCrs2;
  Loss loss;
  int max_evaluations = 2000;
  unsigned seed = 1;  ///< NLopt's random seed (deterministic for the same inputs)
};

struct SolveResult {
  Eigen::VectorXd x;
  double cost = 0.0;  ///< F(x)
  int iterations = 0;
  int evaluations = 0;
  std::string status;  ///< NLopt's result name (e.g. XTOL_REACHED) or the LM's equivalent
};

/// Local minimisation from x0 (clamped into the bounds).
/// @throws std::invalid_argument for sizes that do not match or lower > upper.
SolveResult solveLocal(const LeastSquaresProblem& problem, const Eigen::VectorXd& x0,
                       const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const LocalSolveOptions& options);

/// Global search in the box (finite bounds required), then nothing else: polish the result
/// with solveLocal. @throws std::invalid_argument for infinite bounds.
SolveResult solveGlobal(const LeastSquaresProblem& problem, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const GlobalSolveOptions& options);

/// F(x) = sum rho(r_i) and its gradient J^T psi(r).
double costAndGradient(const LeastSquaresProblem& problem, const Loss& loss,
                       const Eigen::VectorXd& x, Eigen::VectorXd* gradient);

}  // namespace motomu::identification
