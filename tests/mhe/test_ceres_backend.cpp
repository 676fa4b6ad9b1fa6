/// @file test_ceres_backend.cpp
/// The Ceres backend of the MHE (CeresSolver behind NlpSolver, `solver: ceres`): tiny
/// bounded least squares with known optima, the same mu_max as Ipopt on a simulated e = 0.8
/// log, bounds, the budget's timeout, option errors, and the shared conformance fixture.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "default_model.hpp"
#include "estimator_conformance.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/nlp.hpp"
#include "motomu/mhe/register.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {

namespace conformance {

ConformanceCase mheCase();  // test_mhe_estimator.cpp: the shipped mhe.yaml, budget off

/// The Ipopt case on the Ceres backend.
ConformanceCase mheCeresCase() {
  ConformanceCase c = mheCase();
  c.name = "mhe_ceres";
  c.build = [ipopt_build = c.build](const ConfigMap& config) {
    YAML::Node root = config.yaml();  // the node itself: the error tests check its line marks
    if (!root["options"]["solver"]) root["options"]["solver"] = "ceres";
    return ipopt_build(config);
  };
  c.bad_options = {{"solver", "tinysolver"},
                   {"ceres", "{max_iterations: 0}"},
                   {"ceres", "{linear_solver: sparse-schur}"},
                   {"ceres", "{bogus: 1}"},
                   {"horizon", "-3"}};
  return c;
}

INSTANTIATE_TEST_SUITE_P(MheCeres, EstimatorConformance, ::testing::Values(mheCeresCase()),
                         conformanceCaseName);

}  // namespace conformance

namespace mhe {
namespace {

/// min 1/2 [(x - 3)^2 + (y + 1)^2 + (x y + 1)^2 / 4]  s.t.  x <= 1 (y free): a least-squares
/// NLP, with its gradient and Hessian for Ipopt. With x at its bound the optimum in y solves
/// (y + 1) + (y + 1)/4 = 0: y = -1 exactly.
class TinyLeastSquares : public Nlp, public LeastSquaresView {
 public:
  double x_upper = 1.0;
  bool poison = false;  ///< NaN residuals (a failure, not a crash)
  double start[2] = {0.0, 0.0};

  // Nlp
  int numVariables() const override { return 2; }
  int numConstraints() const override { return 0; }
  int numJacobianNonzeros() const override { return 0; }
  int numHessianNonzeros() const override { return 3; }
  void bounds(double* xl, double* xu, double*, double*) const override {
    xl[0] = -10.0, xu[0] = x_upper;
    xl[1] = -kNoBound, xu[1] = kNoBound;
  }
  void startingPoint(double* x) const override { x[0] = start[0], x[1] = start[1]; }
  bool objective(const double* x, bool, double* f) override {
    double r[3];
    residuals(x, r);
    *f = 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    return std::isfinite(*f);
  }
  bool gradient(const double* x, bool, double* g) override {
    double r[3];
    residuals(x, r);
    g[0] = r[0] + r[2] * 0.5 * x[1];
    g[1] = r[1] + r[2] * 0.5 * x[0];
    return true;
  }
  bool constraints(const double*, bool, double*) override { return true; }
  bool jacobian(const double*, bool, int*, int*, double*) override { return true; }
  bool hessian(const double* x, bool, double sigma, const double*, int* rows, int* cols,
               double* v) override {
    if (!v) {
      rows[0] = 0, cols[0] = 0, rows[1] = 1, cols[1] = 0, rows[2] = 1, cols[2] = 1;
      return true;
    }
    double r[3];
    residuals(x, r);
    v[0] = sigma * (1.0 + 0.25 * x[1] * x[1]);
    v[1] = sigma * (0.25 * x[0] * x[1] + 0.5 * r[2]);
    v[2] = sigma * (1.0 + 0.25 * x[0] * x[0]);
    return true;
  }
  LeastSquaresView* leastSquares() override { return this; }

  // LeastSquaresView: one parameter block per variable, one residual block.
  int numParameterBlocks() const override { return 2; }
  int parameterBlockStart(int i) const override { return i; }
  int parameterBlockSize(int) const override { return 1; }
  int numResidualBlocks() const override { return 1; }
  int residualBlockSize(int) const override { return 3; }
  std::vector<int> residualBlockParameters(int) const override { return {0, 1}; }
  bool evaluateResidualBlock(int, const double* const* p, double* r, double** j) override {
    const double x[2] = {p[0][0], p[1][0]};
    residuals(x, r);
    if (j && j[0]) j[0][0] = 1.0, j[0][1] = 0.0, j[0][2] = 0.5 * x[1];
    if (j && j[1]) j[1][0] = 0.0, j[1][1] = 1.0, j[1][2] = 0.5 * x[0];
    return std::isfinite(r[0] + r[1] + r[2]);
  }

 private:
  void residuals(const double* x, double* r) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r[0] = poison ? nan : x[0] - 3.0;
    r[1] = x[1] + 1.0;
    r[2] = 0.5 * (x[0] * x[1] + 1.0);
  }
};

CeresOptions tight() {
  CeresOptions o;
  o.max_iterations = 100;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  return o;
}

TEST(CeresSolver, BoundActiveLeastSquaresEqualsIpopt) {
  TinyLeastSquares nlp;
  CeresSolver ceres(tight());
  const SolveResult r = ceres.solve(nlp);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.status_text;
  EXPECT_EQ(r.status_text, "CONVERGENCE");
  ASSERT_EQ(r.x.size(), 2u);
  EXPECT_DOUBLE_EQ(r.x[0], 1.0);  // on its bound, not beyond
  EXPECT_NEAR(r.x[1], -1.0, 1e-8);
  IpoptOptions io;
  io.tol = 1e-10;
  IpoptSolver ipopt(io);
  const SolveResult ri = ipopt.solve(nlp);
  ASSERT_EQ(ri.status, SolveStatus::kSolved) << ri.status_text;
  EXPECT_NEAR(r.x[0], ri.x[0], 1e-6);
  EXPECT_NEAR(r.x[1], ri.x[1], 1e-6);
  EXPECT_NEAR(r.objective, ri.objective, 1e-6);  // Ipopt's bound relaxation: x = 1 + O(1e-8)
  // Reused (same layout, other bound): the inactive-bound optimum (x, y) with the bound far.
  nlp.x_upper = 10.0;
  nlp.start[0] = 9.0;  // the start outside the new box is clamped into it
  const SolveResult free = ceres.solve(nlp);
  ASSERT_EQ(free.status, SolveStatus::kSolved);
  EXPECT_LT(free.x[0], 10.0);
  EXPECT_GT(free.x[0], 1.5);  // the bound at 1 is gone
  const SolveResult free_ipopt = ipopt.solve(nlp);
  EXPECT_NEAR(free.x[0], free_ipopt.x[0], 1e-6);
  EXPECT_NEAR(free.x[1], free_ipopt.x[1], 1e-6);
}

TEST(CeresSolver, NonFiniteResidualsAndMissingViewAreFailures) {
  TinyLeastSquares nlp;
  nlp.poison = true;
  CeresSolver ceres;
  const SolveResult r = ceres.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::kFailed) << r.status_text;
  class NotLeastSquares : public TinyLeastSquares {
    LeastSquaresView* leastSquares() override { return nullptr; }
  } other;
  const SolveResult r2 = ceres.solve(other);
  EXPECT_EQ(r2.status, SolveStatus::kFailed);
  EXPECT_EQ(r2.status_text, "no least-squares view");
}

TEST(CeresSolver, OptionsValidate) {
  CeresOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(CeresSolver{o}, std::invalid_argument);
  o = CeresOptions{};
  o.linear_solver = "sparse";
  EXPECT_THROW(CeresSolver{o}, std::invalid_argument);
  o = CeresOptions{};
  o.function_tolerance = -1.0;
  EXPECT_THROW(CeresSolver{o}, std::invalid_argument);
}

using test_support::perWheelModel;

MheOptions shippedOptions() {
  const std::string file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe.yaml";
  const ConfigMap root(loadYamlFile(file), file);
  const ConfigMap options = root.map("options");
  MheOptions o = MheOptions::fromConfig(options);
  options.finish();
  o.ipopt.budget_ms = 0.0;
  return o;
}

/// A 4 s sawtooth at e = 0.8 with a friction step 1.0 -> 0.6 at 2 s.
std::vector<Sample> shortLog() {
  Scenario sc = Scenario::defaults();
  sc.duration = 4.0;
  sc.friction = {{2.0, 0.6}};
  sc.seed = 2;
  sc.setExcitation(0.8);
  return simulate(sc).log.samples;
}

/// mu_max of every update and whether its window converged (status not failed / timeout).
struct BackendRun {
  std::vector<double> mu;
  std::vector<bool> converged;
  long failures = 0;
};

BackendRun run(const MheOptions& o, const std::vector<Sample>& samples) {
  MheEstimator est(perWheelModel(), o);
  BackendRun r;
  for (const Sample& s : samples) {
    const Estimate e = est.update(s);
    EXPECT_TRUE(std::isfinite(e.mu_max));
    r.mu.push_back(e.mu_max);
    r.converged.push_back(e.status != EstimateStatus::kFailed &&
                          e.status != EstimateStatus::kTimeout);
  }
  EXPECT_GT(est.statistics().solves, 40);
  EXPECT_EQ(est.statistics().timeouts, 0);
  r.failures = est.statistics().failures;
  return r;
}

/// Both backends solved to tight tolerances (their answer is the window's optimum, not where
/// a loose tolerance stopped).
MheOptions converged(NlpBackend backend) {
  MheOptions o = shippedOptions();
  o.solver = backend;
  o.ipopt.tol = 1e-4;  // 1e-6 or tighter: Ipopt reaches max_iter in some windows
  o.ipopt.acceptable_tol = 1e-4;
  o.ipopt.max_iter = 200;
  o.ceres = tight();
  return o;
}

TEST(MheCeres, SameMuMaxAsIpoptAtEveryUpdate) {
  const std::vector<Sample> samples = shortLog();
  const BackendRun ri = run(converged(NlpBackend::kIpopt), samples);
  const BackendRun rc = run(converged(NlpBackend::kCeres), samples);
  EXPECT_EQ(ri.failures, 0);
  EXPECT_EQ(rc.failures, 0);
  const std::vector<double>& ipopt = ri.mu;
  const std::vector<double>& ceres = rc.mu;
  ASSERT_EQ(ipopt.size(), ceres.size());
  double worst = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < ipopt.size(); ++k) {
    worst = std::max(worst, std::abs(ipopt[k] - ceres[k]));
    moved = std::max(moved, std::abs(ipopt[k] - ipopt[0]));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(moved, 0.1);  // the estimate did move (not two runs stuck at the prior)
}

TEST(MheCeres, BoundActiveMuMaxStaysOnItsBoundLikeIpopt) {
  // True mu_max 1.0 then 0.6, upper bound 0.5: the bound is active in most windows. Ceres
  // ends on the bound exactly (active set); Ipopt's interior point stays up to ~1.5e-3
  // inside it at tol 1e-4 (and reaches max_iter 50 in about a fifth of these windows, which
  // are not compared).
  const std::vector<Sample> log = shortLog();
  const std::vector<Sample> samples(log.begin(), log.begin() + 2000);  // the first 2 s
  MheOptions oi = converged(NlpBackend::kIpopt), oc = converged(NlpBackend::kCeres);
  oi.mu_upper = oc.mu_upper = 0.5;
  oi.mu0 = oc.mu0 = 0.5;
  oi.ipopt.max_iter = 50;  // the shipped limit (at 200 the failing window costs seconds)
  const BackendRun ri = run(oi, samples);
  const BackendRun rc = run(oc, samples);
  EXPECT_EQ(rc.failures, 0);
  int at_bound = 0, compared = 0;
  for (std::size_t k = 0; k < rc.mu.size(); ++k) {
    EXPECT_LE(rc.mu[k], 0.5) << k;
    at_bound += rc.mu[k] == 0.5;
    if (ri.converged[k] && rc.converged[k]) {
      EXPECT_NEAR(rc.mu[k], ri.mu[k], 3e-3) << k;
      ++compared;
    }
  }
  EXPECT_GT(at_bound, static_cast<int>(rc.mu.size() / 4));
  EXPECT_GT(compared, static_cast<int>(rc.mu.size() / 2));
}

TEST(MheCeres, FrozenParameterIsHeldNotRefused) {
  // Slip stiffness estimated: k is frozen (NLP bounds lo = hi) whenever the window leaves the
  // linear region, which Ceres' own bounds refuse ("infeasible bound"); the solver holds it.
  const std::vector<Sample> samples = shortLog();
  MheOptions oi = converged(NlpBackend::kIpopt), oc = converged(NlpBackend::kCeres);
  oi.slip_stiffness.mode = oc.slip_stiffness.mode = StiffnessMode::kEstimate;
  const BackendRun ri = run(oi, samples);
  const BackendRun rc = run(oc, samples);
  EXPECT_EQ(rc.failures, 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < rc.mu.size(); ++k) {
    if (ri.converged[k]) worst = std::max(worst, std::abs(rc.mu[k] - ri.mu[k]));
  }
  EXPECT_LT(worst, 1e-3) << "ipopt failures " << ri.failures;
  std::cout << "frozen k: max |mu ceres - mu ipopt| " << worst << ", ipopt failures " << ri.failures
            << "\n";
}

TEST(MheCeres, BudgetGivesTimeoutAndThePropagatedEstimate) {
  MheOptions o = shippedOptions();
  o.solver = NlpBackend::kCeres;
  o.ipopt.budget_ms = 1e-6;  // the first time check of every solve stops it
  MheEstimator est(perWheelModel(), o);
  const std::vector<Sample> samples = shortLog();
  const std::size_t per_node = static_cast<std::size_t>(std::lround(1000.0 / o.rate));
  double mu0 = std::nan("");
  for (std::size_t k = 0; k < 500; ++k) {
    const Estimate e = est.update(samples[k]);
    ASSERT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.vx) && std::isfinite(e.omega1));
    if (k == 0) mu0 = e.mu_max;
    EXPECT_EQ(e.mu_max, mu0);  // never solved: the prior's mu_max, propagated states
    if (k > 0 && k % per_node == 0) {
      EXPECT_EQ(e.status, EstimateStatus::kTimeout) << k;
      EXPECT_EQ(e.detail, "max_solver_time_reached");
    }
  }
  EXPECT_GT(est.statistics().solves, 10);
  EXPECT_EQ(est.statistics().timeouts, est.statistics().solves);
  const Estimate last = est.update(samples[500]);
  EXPECT_NEAR(last.vx, samples[500].omega2 * 0.299, 0.5);
}

TEST(MheCeres, SolverOptionErrorsNameFileLineAndKey) {
  auto expectError = [](const std::string& yaml, const std::string& key) {
    try {
      const ConfigMap map(YAML::Load(yaml), "opts.yaml");
      MheOptions::fromConfig(map);
      map.finish();
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("opts.yaml:"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  expectError("{horizon: 5,\n solver: levmar}", "solver");
  expectError("{solver: ceres, ceres: {linear_solver: sparse}}", "linear_solver");
  expectError("{solver: ceres, ceres: {max_iterations: 0}}", "ceres.max_iterations");
  expectError("{solver: ceres, ceres: {bogus: 1}}", "ceres.bogus");
  // The line of the bad value.
  try {
    const ConfigMap map(YAML::Load("horizon: 5\nsolver: levmar\n"), "opts.yaml");
    MheOptions::fromConfig(map);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("opts.yaml:2"), std::string::npos) << e.what();
  }
  const ConfigMap ok(YAML::Load("{solver: ceres}"), "opts.yaml");
  EXPECT_EQ(MheOptions::fromConfig(ok).solver, NlpBackend::kCeres);
  EXPECT_EQ(MheOptions{}.solver, NlpBackend::kIpopt);  // the default stays Ipopt
  expectError("{solver: ceres, ceres: {minimizer: dogleg}}", "minimizer");
  const ConfigMap tiny(YAML::Load("{solver: ceres, ceres: {minimizer: tiny}}"), "opts.yaml");
  EXPECT_EQ(MheOptions::fromConfig(tiny).ceres.minimizer, "tiny");
}

// --- ceres::TinySolver (minimizer: tiny) -----------------------------------------------------

/// TinySolver to tight tolerances that it reaches (its function tolerance is on the cost
/// change of an accepted step; 1e-14 would run every window to max_iterations).
CeresOptions tinyTight() {
  CeresOptions o = tight();
  o.minimizer = "tiny";
  o.function_tolerance = 1e-12;
  o.parameter_tolerance = 1e-10;
  o.max_iterations = 50;
  return o;
}

TEST(CeresTinySolver, BoundActiveLeastSquaresEqualsTrustRegionAndIpopt) {
  TinyLeastSquares nlp;
  CeresSolver tiny(tinyTight()), trust(tight());
  const SolveResult r = tiny.solve(nlp);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.status_text;
  ASSERT_EQ(r.x.size(), 2u);
  EXPECT_DOUBLE_EQ(r.x[0], 1.0);  // projected onto its bound, held there by the active set
  EXPECT_NEAR(r.x[1], -1.0, 1e-8);
  const SolveResult rt = trust.solve(nlp);
  EXPECT_NEAR(r.objective, rt.objective, 1e-12);
  // Reused with the bound far: the free optimum of the trust-region path and Ipopt.
  nlp.x_upper = 10.0;
  nlp.start[0] = 9.0;
  const SolveResult free = tiny.solve(nlp);
  ASSERT_EQ(free.status, SolveStatus::kSolved) << free.status_text;
  IpoptOptions io;
  io.tol = 1e-10;
  IpoptSolver ipopt(io);
  const SolveResult free_ipopt = ipopt.solve(nlp);
  EXPECT_GT(free.x[0], 1.5);
  EXPECT_NEAR(free.x[0], free_ipopt.x[0], 1e-6);
  EXPECT_NEAR(free.x[1], free_ipopt.x[1], 1e-6);
}

TEST(CeresTinySolver, NonFiniteResidualsAndIterationLimitAreFailures) {
  TinyLeastSquares nlp;
  nlp.poison = true;
  CeresSolver tiny(tinyTight());
  const SolveResult r = tiny.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::kFailed) << r.status_text;
  TinyLeastSquares ok;
  CeresOptions o = tinyTight();
  o.max_iterations = 1;  // one step cannot reach the tight tolerances from (0, 0)
  CeresSolver one(o);
  const SolveResult r1 = one.solve(ok);
  EXPECT_EQ(r1.status, SolveStatus::kFailed) << r1.status_text;
  EXPECT_EQ(r1.status_text, "HIT_MAX_ITERATIONS");
  CeresOptions bad;
  bad.minimizer = "dogleg";
  EXPECT_THROW(CeresSolver{bad}, std::invalid_argument);
}

MheOptions tinyConverged() {
  MheOptions o = converged(NlpBackend::kCeres);
  o.ceres.minimizer = "tiny";
  return o;
}

TEST(CeresTinySolver, SameMuMaxAsTrustRegionAndIpoptAtEveryUpdate) {
  // The compressed blocks have the cost, gradient and Gauss-Newton Hessian of the full ones:
  // the same optimum as the trust-region path (to its tolerance) and Ipopt's.
  const std::vector<Sample> samples = shortLog();
  const BackendRun ri = run(converged(NlpBackend::kIpopt), samples);
  const BackendRun rc = run(converged(NlpBackend::kCeres), samples);
  const BackendRun rt = run(tinyConverged(), samples);
  EXPECT_EQ(rt.failures, 0);
  ASSERT_EQ(rt.mu.size(), rc.mu.size());
  double worst_ipopt = 0.0, worst_trust = 0.0;
  for (std::size_t k = 0; k < rt.mu.size(); ++k) {
    worst_ipopt = std::max(worst_ipopt, std::abs(rt.mu[k] - ri.mu[k]));
    worst_trust = std::max(worst_trust, std::abs(rt.mu[k] - rc.mu[k]));
  }
  EXPECT_LT(worst_ipopt, 1e-3);
  EXPECT_LT(worst_trust, 1e-5);
}

TEST(CeresTinySolver, BoundActiveAndFrozenParametersLikeTrustRegion) {
  const std::vector<Sample> log = shortLog();
  const std::vector<Sample> samples(log.begin(), log.begin() + 2000);
  MheOptions oc = converged(NlpBackend::kCeres), ot = tinyConverged();
  oc.mu_upper = ot.mu_upper = 0.5;
  oc.mu0 = ot.mu0 = 0.5;
  const BackendRun rc = run(oc, samples);
  const BackendRun rt = run(ot, samples);
  EXPECT_EQ(rt.failures, 0);
  int at_bound = 0;
  for (std::size_t k = 0; k < rt.mu.size(); ++k) {
    EXPECT_LE(rt.mu[k], 0.5) << k;
    at_bound += rt.mu[k] == 0.5;
    EXPECT_NEAR(rt.mu[k], rc.mu[k], 1e-5) << k;
  }
  EXPECT_GT(at_bound, static_cast<int>(rt.mu.size() / 4));
  // Slip stiffness estimated: k frozen (lo = hi) outside the linear region.
  MheOptions fc = converged(NlpBackend::kCeres), ft = tinyConverged();
  fc.slip_stiffness.mode = ft.slip_stiffness.mode = StiffnessMode::kEstimate;
  const BackendRun kc = run(fc, samples);
  const BackendRun kt = run(ft, samples);
  EXPECT_EQ(kt.failures, 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < kt.mu.size(); ++k)
    worst = std::max(worst, std::abs(kt.mu[k] - kc.mu[k]));
  EXPECT_LT(worst, 1e-4);
}

TEST(CeresTinySolver, BudgetGivesTimeoutAndThePropagatedEstimate) {
  MheOptions o = shippedOptions();
  o.solver = NlpBackend::kCeres;
  o.ceres.minimizer = "tiny";
  o.ipopt.budget_ms = 1e-6;  // expired before the first round
  MheEstimator est(perWheelModel(), o);
  const std::vector<Sample> samples = shortLog();
  const std::size_t per_node = static_cast<std::size_t>(std::lround(1000.0 / o.rate));
  double mu0 = std::nan("");
  for (std::size_t k = 0; k < 300; ++k) {
    const Estimate e = est.update(samples[k]);
    ASSERT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.vx));
    if (k == 0) mu0 = e.mu_max;
    EXPECT_EQ(e.mu_max, mu0);
    if (k > 0 && k % per_node == 0) {
      EXPECT_EQ(e.status, EstimateStatus::kTimeout) << k;
    }
  }
  EXPECT_EQ(est.statistics().timeouts, est.statistics().solves);
}

}  // namespace
}  // namespace mhe
}  // namespace motomu
