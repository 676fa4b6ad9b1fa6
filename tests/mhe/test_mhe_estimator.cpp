/// @file test_mhe_estimator.cpp
/// The `mhe` estimator behind the estimator contract: the shared conformance fixture, options,
/// failure handling, bounds under adversarial data, sample bookkeeping.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "default_model.hpp"
#include "estimator_conformance.hpp"
#include "motomu/core/error.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/register.hpp"

namespace motomu {

namespace conformance {

/// The shipped mhe.yaml with the wall-clock budget switched off: the budget is the one
/// deliberately machine-dependent element (a loaded machine times out other solves), and the
/// fixture asks for bit-identical runs. The budget path has its own tests below.
ConformanceCase mheCase() {
  ConformanceCase c;
  c.name = "mhe";
  c.config_file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe.yaml";
  c.build = [](const ConfigMap& config) {
    // The node itself, not a clone: a clone loses the line marks the error tests check.
    YAML::Node root = config.yaml();
    root["options"]["budget_ms"] = 0;
    EstimatorRegistry registry;
    mhe::registerEstimators(registry);
    return registry.build(ConfigMap(root, config.file()));
  };
  c.bad_options = {{"horizon", "-3"},         {"mu_lower", "2.0"},    {"rate", "0"},
                   {"mu_model", "sometimes"}, {"hessian", "bfgs"},    {"q_mu", "-1"},
                   {"sigma_ax", "0"},         {"arrival", "magic"},   {"warm_start", "dual"},
                   {"stiffness_limit", "3"},  {"ipopt", "{tol: -1}"}, {"ipopt", "{bogus: 1}"}};
  return c;
}

/// The shipped full-information.yaml with a 0.4 s window and the MHE's solver tolerance: the
/// contract does not depend on the window length (its own tests are test_full_information.cpp),
/// and the shipped 12 s window would make the fixture's 24 s logs take minutes.
ConformanceCase fullInformationCase() {
  ConformanceCase c;
  c.name = "full_information";
  c.config_file = MOTOMU_DATA_DIR "/benchmarks/estimators/full-information.yaml";
  c.build = [](const ConfigMap& config) {
    YAML::Node root = config.yaml();
    root["options"]["window_s"] = 0.4;
    YAML::Node ipopt = root["options"]["ipopt"];
    if (ipopt.IsMap() && ipopt["tol"] && ipopt["tol"].as<double>() == 1.0e-3) {
      ipopt["tol"] = 0.1;  // the shipped tolerance, not one a bad-option test put there
      ipopt["acceptable_tol"] = 0.1;
    }
    EstimatorRegistry registry;
    mhe::registerEstimators(registry);
    return registry.build(ConfigMap(root, config.file()));
  };
  // (window_s errors: test_full_information.cpp; the build above sets window_s.)
  c.bad_options = {{"horizon", "20"},      {"rate", "0"},  {"mu_lower", "2.0"},
                   {"arrival", "magic"},   {"q_mu", "-1"}, {"ipopt", "{tol: -1}"},
                   {"ipopt", "{bogus: 1}"}};
  return c;
}

INSTANTIATE_TEST_SUITE_P(Mhe, EstimatorConformance,
                         ::testing::Values(mheCase(), fullInformationCase()), conformanceCaseName);

}  // namespace conformance

namespace mhe {
namespace {

using test_support::perWheelModel;

MheOptions shippedOptions() {
  const std::string file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe.yaml";
  const ConfigMap root(loadYamlFile(file), file);
  const ConfigMap options = root.map("options");
  MheOptions o = MheOptions::fromConfig(options);
  options.finish();
  return o;
}

std::vector<Sample> sawtooth(double duration, std::uint64_t seed = 1) {
  Scenario s = Scenario::defaults();
  s.duration = duration;
  s.seed = seed;
  return simulate(s).log.samples;
}

TEST(MheOptions, ShippedFileLoadsAndValidates) {
  const MheOptions o = shippedOptions();
  EXPECT_EQ(o.horizon, 5);
  EXPECT_DOUBLE_EQ(o.rate, 25.0);
  EXPECT_EQ(o.ipopt.max_iter, 50);
  EXPECT_NO_THROW(o.validate());
}

TEST(MheOptions, UnknownAndBadKeysAreInputErrorsNamingTheKey) {
  auto expectError = [](const std::string& yaml, const std::string& key) {
    try {
      const ConfigMap map(YAML::Load(yaml), "opts.yaml");
      MheOptions::fromConfig(map);
      map.finish();
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("opts.yaml"), std::string::npos) << e.what();
    }
  };
  expectError("{horizn: 20}", "horizn");
  expectError("{horizon: 2.5}", "horizon");
  expectError("{ipopt: {tol: 1e-3, max_itr: 3}}", "ipopt.max_itr");
  expectError("{ipopt: {mu_strategy: quick}}", "mu_strategy");
  expectError("{mu0: 2.0}", "mu0");  // outside [mu_lower, mu_upper]
  expectError("{mu_lower: 0.5, mu_upper: 0.4}", "mu_upper");
  expectError("{mu_min: 0.5}", "mu_lower");  // the former name, refused with the new one
  expectError("{ipopt: {tol: 1e-2, acceptable_tol: 1e-3}}", "ipopt");
  expectError("{budget_ms: -1}", "budget_ms");
  expectError("{jump_threshold: -1}", "jump_threshold");
  expectError("{jump_threshold: 10, mu_model: constant}", "jump_threshold");
  expectError("{jump_period: 0}", "jump_period");
  expectError("{jump_solver: snopt}", "jump_solver");
  // The accelerometer offset is a joint-EKF state; the MHE says so instead of ignoring it.
  expectError("{ax_offset: {mode: learn}}", "ax_offset.mode");
  expectError("{radius_scale: {sigma0: -1}}", "radius_scale.sigma0");
  expectError("{torque_scale: {wheels: both}}", "torque_scale.wheels");
  expectError("{ax_offset: {q: 0}}", "ax_offset.q");
}

TEST(MheEstimator, SolvesOnlyAtNodesAndReportsIterations) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;
  MheEstimator est(perWheelModel(), o);
  const std::vector<Sample> samples = sawtooth(1.0);
  // 1 kHz samples, nodes at o.rate: every (1000 / rate)-th sample after the first closes an
  // interval (40 for the shipped 25 Hz).
  const std::size_t per_node = static_cast<std::size_t>(std::lround(1000.0 / o.rate));
  ASSERT_GE(per_node, 2u);
  int solves = 0;
  // (update_us is a timing: benchmarks measure it; the conformance tests check it is finite.)
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Estimate e = est.update(samples[k]);
    EXPECT_EQ(e.t, samples[k].t);
    if (k > 0 && k % per_node == 0) {
      EXPECT_GE(e.iterations, 1) << k;
      EXPECT_EQ(e.status, EstimateStatus::kOk) << k << " " << e.detail;
      ++solves;
    } else {
      EXPECT_EQ(e.iterations, 0) << k;
    }
  }
  // One solve per node of the 1 s log (not a pass on an empty log).
  EXPECT_EQ(solves, static_cast<int>((samples.size() - 1) / per_node));
  EXPECT_GE(solves, 20);
  EXPECT_EQ(est.statistics().solves, solves);
  EXPECT_EQ(est.statistics().failures + est.statistics().timeouts, 0);
}

TEST(MheEstimator, EstimateDoesNotDependOnWhereTheNodeGridFalls) {
  // The shipped sawtooth (e = 0.8, 2 s segments from t = 0) puts the 25 Hz nodes on the torque
  // reversals; the same log without its first 26 samples puts them 14 ms off. Both runs must
  // tell the same mu_max: with one operating point per interval (from the interval's mean
  // a_x) the shifted run reached the upper bound at every ramp end (differences up to 0.48;
  // per-sample operating points: <= 0.07).
  Scenario sc = Scenario::defaults();
  sc.duration = 10.0;
  sc.friction = {{5.0, 0.6}};
  sc.seed = 1;
  sc.setExcitation(0.8);
  const std::vector<Sample> aligned = simulate(sc).log.samples;
  const std::vector<Sample> shifted(aligned.begin() + 26, aligned.end());
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;
  MheEstimator a(perWheelModel(), o), b(perWheelModel(), o);
  std::vector<double> mu_a;
  for (const Sample& x : aligned) mu_a.push_back(a.update(x).mu_max);
  double worst = 0.0;
  for (std::size_t k = 0; k < shifted.size(); ++k) {
    const double mu_b = b.update(shifted[k]).mu_max;
    if (shifted[k].t > 3.0) worst = std::max(worst, std::abs(mu_b - mu_a[k + 26]));
  }
  EXPECT_LT(worst, 0.1);
}

TEST(MheEstimator, TimeoutKeepsThePropagatedEstimateAndRecovers) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 1e-6;  // every solve stops at its first intermediate callback
  MheEstimator est(perWheelModel(), o);
  const std::vector<Sample> samples = sawtooth(0.5);
  double mu0 = std::nan("");
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Estimate e = est.update(samples[k]);
    ASSERT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.vx) && std::isfinite(e.omega1));
    if (k == 0) mu0 = e.mu_max;
    EXPECT_EQ(e.mu_max, mu0);  // never solved: the prior's mu_max, propagated states
    if (k > 0 && k % static_cast<std::size_t>(std::lround(1000.0 / o.rate)) == 0) {
      EXPECT_EQ(e.status, EstimateStatus::kTimeout);
      EXPECT_EQ(e.detail, "User_Requested_Stop");
    }
  }
  EXPECT_EQ(est.statistics().timeouts, est.statistics().solves);
  // The propagated states follow the bike (the model is run with the logged torques).
  const Estimate last = est.update(samples.back());
  EXPECT_NEAR(last.vx, samples.back().omega2 * 0.299, 0.5);
}

TEST(MheEstimator, FailedSolvesReportIpoptStatusAndRecover) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;
  o.ipopt.tol = 1e-12;  // unreachable in one iteration ...
  o.ipopt.acceptable_tol = 1e-12;
  o.ipopt.max_iter = 1;  // ... so every solve ends with Maximum_Iterations_Exceeded
  MheEstimator est(perWheelModel(), o);
  const std::vector<Sample> samples = sawtooth(0.3);
  int failed = 0;
  for (const Sample& s : samples) {
    const Estimate e = est.update(s);
    ASSERT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.mu_sigma));
    if (e.status == EstimateStatus::kFailed) {
      EXPECT_EQ(e.detail, "Maximum_Iterations_Exceeded");
      ++failed;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_EQ(est.statistics().failures, failed);
}

TEST(MheEstimator, BoundsHoldUnderAdversarialData) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;  // deterministic: max_iter bounds each solve, not the machine load
  o.mu_lower = 0.2;
  o.mu_upper = 1.2;
  o.mu0 = 0.8;
  for (MuModel mode : {MuModel::kRandomWalk, MuModel::kConstant}) {
    o.mu_model = mode;
    MheEstimator est(perWheelModel(), o);
    std::vector<Sample> samples = sawtooth(3.0, 5);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t k = 300; k < samples.size(); ++k) {
      Sample& s = samples[k];
      if (k < 1300) {  // the wheels claim 50 % slip without torque or acceleration: the
                       // tyres transmit no force, mu_max "must" be tiny
        s.omega1 = 0.5 * s.omega1, s.omega2 = 1.5 * s.omega2, s.T1 = 0.0, s.T2 = 0.0;
        s.ax = 0.0;
      } else if (k < 2300) {  // full brake torque without any deceleration: mu_max "huge"
        s.T1 = -2500.0, s.ax = 0.0, s.omega1 = 20.0 / 0.294;
      } else {  // noise in every channel, speed collapsing to standstill
        s.ax = 20.0 * u(rng), s.T1 = 2000.0 * u(rng), s.T2 = 2000.0 * u(rng);
        s.omega1 = std::max(0.0, 60.0 * (1.0 - (k - 2300) / 500.0) + 30.0 * u(rng));
        s.omega2 = std::max(0.0, 60.0 * (1.0 - (k - 2300) / 500.0) + 30.0 * u(rng));
      }
    }
    double lo = 10.0, hi = -10.0;
    for (const Sample& s : samples) {
      const Estimate e = est.update(s);
      ASSERT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.vx) && std::isfinite(e.mu_sigma));
      ASSERT_GE(e.mu_max, o.mu_lower);
      ASSERT_LE(e.mu_max, o.mu_upper);
      ASSERT_GE(e.vx, o.vx_min);
      ASSERT_GE(e.omega1, 0.0);
      ASSERT_GE(e.omega2, 0.0);
      lo = std::min(lo, e.mu_max), hi = std::max(hi, e.mu_max);
    }
    // The data did push the estimate into both bounds (the bounds were exercised).
    EXPECT_LT(lo, o.mu_lower + 0.05) << "mode " << static_cast<int>(mode);
    EXPECT_GT(hi, o.mu_upper - 0.05) << "mode " << static_cast<int>(mode);
  }
}

TEST(MheEstimator, StiffnessLearnsOnlyInTheLinearRegion) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;
  o.slip_stiffness.mode = StiffnessMode::kEstimate;
  const std::vector<Sample> log = sawtooth(4.0);
  EstimatorModel stiff = perWheelModel();  // presumes the tyres 20 % stiffer than the plant's
  stiff.front.lkx *= 1.2;
  stiff.rear.lkx *= 1.2;
  auto final_estimate = [&](double linear_utilisation) {
    o.slip_stiffness.linear_utilisation = linear_utilisation;
    MheEstimator est(stiff, o);
    Estimate e;
    for (const Sample& s : log) e = est.update(s);
    EXPECT_EQ(e.stiffness_count, 1);
    return e;
  };
  // Every window beyond 1 % utilisation: k is a consider parameter throughout, its mean stays
  // at the prior and its variance only grows.
  const Estimate frozen = final_estimate(0.01);
  EXPECT_EQ(frozen.stiffness[0], 1.0);
  EXPECT_GT(frozen.stiffness_sigma[0], o.slip_stiffness.sigma0);
  // Learning on every window moves it towards 1 / 1.2 and shrinks its variance.
  const Estimate free = final_estimate(1.0);
  EXPECT_LT(free.stiffness[0], 0.95);
  EXPECT_LT(free.stiffness_sigma[0], o.slip_stiffness.sigma0);
}

TEST(MheEstimator, ConstantMuModeAndFixedArrivalRun) {
  MheOptions o = shippedOptions();
  o.ipopt.budget_ms = 0.0;
  o.mu_model = MuModel::kConstant;
  o.arrival = ArrivalMode::kFixed;
  o.huber_delta = 2.0;
  MheEstimator est(perWheelModel(), o);
  for (const Sample& s : sawtooth(1.0)) {
    const Estimate e = est.update(s);
    ASSERT_TRUE(std::isfinite(e.mu_max));
    ASSERT_NE(e.status, EstimateStatus::kFailed) << e.detail;
  }
  // 1 s at 25 Hz: one solve per node after the first.
  EXPECT_GE(est.statistics().solves, static_cast<int>(o.rate) - 1);
}

}  // namespace
}  // namespace mhe
}  // namespace motomu
