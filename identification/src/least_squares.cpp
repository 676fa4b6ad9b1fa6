/// @file least_squares.cpp
/// Bounded robust least squares: Levenberg-Marquardt on the exact Jacobian; NLopt's local
/// gradient and global algorithms through the one NLopt adapter (nlopt_adapter.hpp).
#include "motomu/identification/least_squares.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "motomu/identification/nlopt_adapter.hpp"

namespace motomu::identification {

const char* toString(LossFunction loss) {
  return loss == LossFunction::kSquared ? "squared" : "huber";
}

const char* toString(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::kLevenbergMarquardt:
      return "LM";
    case LocalAlgorithm::kSlsqp:
      return "LD_SLSQP";
    case LocalAlgorithm::kLbfgs:
      return "LD_LBFGS";
    case LocalAlgorithm::kMma:
      return "LD_MMA";
  }
  return "?";
}

const char* toString(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::kNone:
      return "none";
    case GlobalAlgorithm::kCrs2:
      return "GN_CRS2_LM";
    case GlobalAlgorithm::kMlsl:
      return "G_MLSL_LDS";
  }
  return "?";
}

double costAndGradient(const LeastSquaresProblem& problem, const Loss& loss,
                       const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  Eigen::VectorXd r(problem.residualCount());
  Eigen::MatrixXd j;
  problem.evaluate(x, r, gradient ? &j : nullptr);
  double cost = 0.0;
  Eigen::VectorXd psi(r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    cost += loss.rho(r(i));
    psi(i) = loss.psi(r(i));
  }
  if (gradient) *gradient = j.transpose() * psi;
  return cost;
}

namespace {

void checkBounds(const LeastSquaresProblem& problem, const Eigen::VectorXd& lower,
                 const Eigen::VectorXd& upper) {
  const int n = problem.parameterCount();
  if (lower.size() != n || upper.size() != n)
    throw std::invalid_argument("least squares: bounds do not match the parameter count");
  for (int j = 0; j < n; ++j) {
    if (!(lower(j) <= upper(j)))
      throw std::invalid_argument("least squares: lower bound above upper bound");
  }
}

double sumRho(const Loss& loss, const Eigen::VectorXd& r) {
  double c = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) c += loss.rho(r(i));
  return c;
}

/// Levenberg-Marquardt with Marquardt scaling, IRLS weights for robust losses and an active
/// set for the bounds: a variable on a bound whose gradient points out of the box is held.
SolveResult levenbergMarquardt(const LeastSquaresProblem& problem, const Eigen::VectorXd& x0,
                               const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               const LocalSolveOptions& o) {
  const int n = problem.parameterCount();
  const int m = problem.residualCount();
  SolveResult out;
  Eigen::VectorXd x = x0.cwiseMax(lower).cwiseMin(upper);
  Eigen::VectorXd r(m), r_trial(m);
  Eigen::MatrixXd jac(m, n);
  problem.evaluate(x, r, &jac);
  out.evaluations = 1;
  double cost = sumRho(o.loss, r);
  double mu = -1.0, nu = 2.0;
  out.status = "MAXITER_REACHED";
  Eigen::VectorXd psi(m), w(m), g(n), step(n), x_trial(n);
  Eigen::MatrixXd h(n, n);
  for (int it = 0; it < o.max_iterations; ++it) {
    out.iterations = it + 1;
    for (int i = 0; i < m; ++i) {
      psi(i) = o.loss.psi(r(i));
      w(i) = o.loss.weight(r(i));
    }
    g.noalias() = jac.transpose() * psi;
    h.noalias() = jac.transpose() * w.asDiagonal() * jac;
    std::vector<int> free;
    for (int j = 0; j < n; ++j) {
      const bool held = (x(j) <= lower(j) && g(j) > 0) || (x(j) >= upper(j) && g(j) < 0);
      if (!held) free.push_back(j);
    }
    const int nf = static_cast<int>(free.size());
    if (nf == 0) {
      out.status = "XTOL_REACHED";  // every variable held on a bound
      break;
    }
    Eigen::MatrixXd hf(nf, nf);
    Eigen::VectorXd gf(nf), diag(nf);
    double max_diag = 0.0;
    for (int a = 0; a < nf; ++a) {
      gf(a) = g(free[a]);
      for (int b = 0; b < nf; ++b) hf(a, b) = h(free[a], free[b]);
      max_diag = std::max(max_diag, hf(a, a));
    }
    if (!(max_diag > 0)) {
      out.status = "XTOL_REACHED";  // flat: no residual depends on the free variables
      break;
    }
    for (int a = 0; a < nf; ++a) diag(a) = std::max(hf(a, a), 1e-12 * max_diag);
    if (mu < 0) mu = 1e-3;
    bool accepted = false;
    double cost_trial = cost;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      Eigen::MatrixXd a = hf;
      a.diagonal() += mu * diag;
      const Eigen::VectorXd df = a.ldlt().solve(-gf);
      step.setZero();
      for (int k = 0; k < nf; ++k) step(free[k]) = df(k);
      x_trial = (x + step).cwiseMax(lower).cwiseMin(upper);
      const Eigen::VectorXd dx = x_trial - x;
      problem.evaluate(x_trial, r_trial, nullptr);
      ++out.evaluations;
      cost_trial = sumRho(o.loss, r_trial);
      const double predicted = -(g.dot(dx) + 0.5 * dx.dot(h * dx));
      if (std::isfinite(cost_trial) && cost_trial < cost) {
        const double ratio = predicted > 0 ? (cost - cost_trial) / predicted : 0.0;
        mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3));
        nu = 2.0;
        accepted = true;
      } else {
        if (dx.norm() <= o.x_tolerance * (x.norm() + o.x_tolerance)) break;
        mu *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      out.status = "XTOL_REACHED";  // no decreasing step down to the tolerance
      break;
    }
    const Eigen::VectorXd dx = x_trial - x;
    const double decrease = cost - cost_trial;
    x = x_trial;
    r = r_trial;
    cost = cost_trial;
    problem.evaluate(x, r, &jac);
    ++out.evaluations;
    if (dx.norm() <= o.x_tolerance * (x.norm() + o.x_tolerance)) {
      out.status = "XTOL_REACHED";
      break;
    }
    if (decrease <= o.f_tolerance * cost) {
      out.status = "FTOL_REACHED";
      break;
    }
  }
  out.x = x;
  out.cost = cost;
  return out;
}

/// F in the unit box u in [0, 1]^n, x = lower + (upper - lower) u; keeps the best point seen
/// (NLopt may throw after having found it).
class UnitBoxObjective {
 public:
  UnitBoxObjective(const LeastSquaresProblem& p, const Loss& loss, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper)
      : problem_(p), loss_(loss), lower_(lower), span_(upper - lower) {}

  double operator()(const std::vector<double>& u, std::vector<double>& grad) {
    const Eigen::VectorXd x = toX(u);
    Eigen::VectorXd g;
    const double f = costAndGradient(problem_, loss_, x, grad.empty() ? nullptr : &g);
    ++evaluations_;
    for (std::size_t j = 0; j < grad.size(); ++j) grad[j] = g(j) * span_(j);  // dF/du = dF/dx dx/du
    if (std::isfinite(f) && f < best_cost_) best_cost_ = f, best_x_ = x;
    return std::isfinite(f) ? f : std::numeric_limits<double>::max();
  }

  Eigen::VectorXd toX(const std::vector<double>& u) const {
    Eigen::VectorXd x(span_.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) x(j) = lower_(j) + span_(j) * u[j];
    return x;
  }
  std::vector<double> toU(const Eigen::VectorXd& x) const {
    std::vector<double> u(static_cast<std::size_t>(x.size()));
    for (Eigen::Index j = 0; j < x.size(); ++j)
      u[j] = span_(j) > 0 ? std::clamp((x(j) - lower_(j)) / span_(j), 0.0, 1.0) : 0.0;
    return u;
  }
  int evaluations() const { return evaluations_; }
  const Eigen::VectorXd& bestX() const { return best_x_; }
  double bestCost() const { return best_cost_; }

 private:
  const LeastSquaresProblem& problem_;
  Loss loss_;
  Eigen::VectorXd lower_, span_;
  int evaluations_ = 0;
  Eigen::VectorXd best_x_;
  double best_cost_ = std::numeric_limits<double>::infinity();
};

/// Runs NLopt (options' algorithm and stopping rules, on the unit box) on the objective from
/// u; fills the result with the best point.
SolveResult runNlopt(NloptOptions options, UnitBoxObjective& objective, std::vector<double> u) {
  const std::size_t n = u.size();
  options.lower.assign(n, 0.0);
  options.upper.assign(n, 1.0);
  SolveResult out;
  try {
    out.status = nloptMinimise(
                     options,
                     [&objective](const std::vector<double>& x, std::vector<double>& grad) {
                       return objective(x, grad);
                     },
                     u)
                     .result;
  } catch (const std::exception&) {
    out.status = "FAILURE";  // the objective threw
  }
  out.x = objective.bestX().size() ? objective.bestX() : objective.toX(u);
  out.cost = objective.bestCost();
  out.evaluations = objective.evaluations();
  out.iterations = objective.evaluations();
  return out;
}

}  // namespace

SolveResult solveLocal(const LeastSquaresProblem& problem, const Eigen::VectorXd& x0,
                       const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const LocalSolveOptions& options) {
  checkBounds(problem, lower, upper);
  if (x0.size() != problem.parameterCount())
    throw std::invalid_argument("least squares: start does not match the parameter count");
  if (options.algorithm == LocalAlgorithm::kLevenbergMarquardt)
    return levenbergMarquardt(problem, x0, lower, upper, options);
  for (int j = 0; j < problem.parameterCount(); ++j) {
    if (!std::isfinite(lower(j)) || !std::isfinite(upper(j)))
      throw std::invalid_argument("least squares: NLopt local algorithms need finite bounds");
  }
  NloptOptions nlopt;
  nlopt.algorithm = options.algorithm == LocalAlgorithm::kSlsqp   ? NloptAlgorithm::kLdSlsqp
                    : options.algorithm == LocalAlgorithm::kLbfgs ? NloptAlgorithm::kLdLbfgs
                                                                  : NloptAlgorithm::kLdMma;
  nlopt.x_tolerance_rel = options.x_tolerance;
  nlopt.f_tolerance_rel = options.f_tolerance;
  nlopt.max_evaluations = 10 * options.max_iterations;
  UnitBoxObjective objective(problem, options.loss, lower, upper);
  return runNlopt(nlopt, objective, objective.toU(x0.cwiseMax(lower).cwiseMin(upper)));
}

SolveResult solveGlobal(const LeastSquaresProblem& problem, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const GlobalSolveOptions& options) {
  checkBounds(problem, lower, upper);
  const int n = problem.parameterCount();
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(lower(j)) || !std::isfinite(upper(j)))
      throw std::invalid_argument("least squares: a global search needs finite bounds");
  }
  if (options.algorithm == GlobalAlgorithm::kNone)
    throw std::invalid_argument("least squares: solveGlobal needs a global algorithm");
  UnitBoxObjective objective(problem, options.loss, lower, upper);
  NloptOptions nlopt;
  nlopt.seed = options.seed;
  nlopt.max_evaluations = options.max_evaluations;
  if (options.algorithm == GlobalAlgorithm::kCrs2) {
    nlopt.algorithm = NloptAlgorithm::kGnCrs2Lm;
    nlopt.f_tolerance_rel = 1e-10;
  } else {
    nlopt.algorithm = NloptAlgorithm::kGMlslLds;
    nlopt.local = NloptLocalOptions{NloptAlgorithm::kLdLbfgs, 1e-6, 200};
  }
  return runNlopt(nlopt, objective, std::vector<double>(n, 0.5));
}

}  // namespace motomu::identification
