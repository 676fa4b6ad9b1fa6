/// @file test_ipopt_adapter.cpp
/// Tiny NLPs with known optima through the TNLP adapter (motomu::mhe::IpoptSolver).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motomu/mhe/nlp.hpp"

namespace motomu::mhe {
namespace {

/// min (x-1)^2 + (y-2)^2  s.t.  x + y <= 2,  x in [-10, 10], y unbounded.
/// KKT: the constraint is active, x = y - 1 and x + y = 2 -> (0.5, 1.5), lambda = 1.
class TinyQp : public Nlp {
 public:
  double start_x = 0.0, start_y = 0.0;
  bool poison = false;  ///< return NaN objective (solver must report failure, not crash)
  int numVariables() const override { return 2; }
  int numConstraints() const override { return 1; }
  int numJacobianNonzeros() const override { return 2; }
  int numHessianNonzeros() const override { return 2; }
  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    xl[0] = -10.0, xu[0] = 10.0;
    xl[1] = -kNoBound, xu[1] = kNoBound;
    gl[0] = -kNoBound, gu[0] = 2.0;
  }
  void startingPoint(double* x) const override { x[0] = start_x, x[1] = start_y; }
  bool objective(const double* x, bool, double* f) override {
    *f = poison ? std::numeric_limits<double>::quiet_NaN()
                : (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2);
    return true;
  }
  bool gradient(const double* x, bool, double* g) override {
    g[0] = 2 * (x[0] - 1), g[1] = 2 * (x[1] - 2);
    return true;
  }
  bool constraints(const double* x, bool, double* g) override {
    g[0] = x[0] + x[1];
    return true;
  }
  bool jacobian(const double*, bool, int* rows, int* cols, double* values) override {
    if (!values) {
      rows[0] = 0, cols[0] = 0, rows[1] = 0, cols[1] = 1;
    } else {
      values[0] = 1.0, values[1] = 1.0;
    }
    return true;
  }
  bool hessian(const double*, bool, double sigma, const double*, int* rows, int* cols,
               double* values) override {
    if (!values) {
      rows[0] = 0, cols[0] = 0, rows[1] = 1, cols[1] = 1;
    } else {
      values[0] = 2 * sigma, values[1] = 2 * sigma;
    }
    return true;
  }
};

TEST(IpoptAdapter, TinyQpKnownOptimum) {
  IpoptOptions o;
  o.tol = 1e-10;
  o.acceptable_tol = 1e-8;
  o.max_iter = 100;
  IpoptSolver solver(o);
  TinyQp nlp;
  const SolveResult r = solver.solve(nlp);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.status_text;
  EXPECT_EQ(r.status_text, "Solve_Succeeded");
  ASSERT_EQ(r.x.size(), 2u);
  EXPECT_NEAR(r.x[0], 0.5, 1e-7);
  EXPECT_NEAR(r.x[1], 1.5, 1e-7);
  ASSERT_EQ(r.lambda.size(), 1u);
  EXPECT_NEAR(r.lambda[0], 1.0, 1e-6);
  EXPECT_NEAR(r.objective, 0.5, 1e-6);
  EXPECT_GT(r.iterations, 0);
}

TEST(IpoptAdapter, ReusedSolverAndInactiveBound) {
  IpoptOptions o;
  o.tol = 1e-10;
  o.acceptable_tol = 1e-8;
  o.max_iter = 100;
  IpoptSolver solver(o);
  for (int k = 0; k < 3; ++k) {  // the same application solves repeatedly
    TinyQp nlp;
    nlp.start_x = -5.0 + 3.0 * k, nlp.start_y = 7.0 - k;
    const SolveResult r = solver.solve(nlp);
    ASSERT_EQ(r.status, SolveStatus::kSolved) << r.status_text;
    EXPECT_NEAR(r.x[0], 0.5, 1e-7);
    EXPECT_NEAR(r.x[1], 1.5, 1e-7);
    EXPECT_NEAR(r.z_l[0], 0.0, 1e-6);  // x bounds inactive
  }
}

TEST(IpoptAdapter, DualWarmStartFromSolution) {
  IpoptOptions o;
  o.tol = 1e-10;
  o.acceptable_tol = 1e-8;
  o.max_iter = 100;
  IpoptSolver cold(o);
  TinyQp nlp;
  const SolveResult first = cold.solve(nlp);
  ASSERT_EQ(first.status, SolveStatus::kSolved);

  // Start at the solution with its multipliers: the warm solve needs (far) fewer iterations.
  class Warm : public TinyQp {
   public:
    SolveResult prev;
    void startingPoint(double* x) const override { x[0] = prev.x[0], x[1] = prev.x[1]; }
    bool startingMultipliers(double* zl, double* zu, double* lambda) const override {
      zl[0] = prev.z_l[0], zl[1] = prev.z_l[1], zu[0] = prev.z_u[0], zu[1] = prev.z_u[1];
      lambda[0] = prev.lambda[0];
      return true;
    }
  } warm;
  warm.prev = first;
  o.warm_start_init_point = true;
  o.mu_init = 1e-9;
  IpoptSolver hot(o);
  const SolveResult second = hot.solve(warm);
  ASSERT_EQ(second.status, SolveStatus::kSolved) << second.status_text;
  EXPECT_NEAR(second.x[0], 0.5, 1e-7);
  EXPECT_NEAR(second.x[1], 1.5, 1e-7);
  EXPECT_LT(second.iterations, first.iterations);
}

TEST(IpoptAdapter, BudgetStopsWithTimeout) {
  IpoptOptions o;
  o.budget_ms = 1e-9;  // already exceeded at the first intermediate callback
  IpoptSolver solver(o);
  TinyQp nlp;
  const SolveResult r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::kTimeout);
  EXPECT_EQ(r.status_text, "User_Requested_Stop");
}

TEST(IpoptAdapter, NonFiniteObjectiveIsAFailureNotACrash) {
  IpoptSolver solver;
  TinyQp nlp;
  nlp.poison = true;
  const SolveResult r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::kFailed);
  EXPECT_FALSE(r.status_text.empty());
  EXPECT_NE(r.status_text, "Solve_Succeeded");
}

TEST(IpoptAdapter, OptionsValidate) {
  IpoptOptions o;
  o.tol = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = IpoptOptions{};
  o.mu_strategy = "fast";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = IpoptOptions{};
  o.acceptable_tol = o.tol / 2;
  EXPECT_THROW(IpoptSolver{o}, std::invalid_argument);
}

}  // namespace
}  // namespace motomu::mhe
