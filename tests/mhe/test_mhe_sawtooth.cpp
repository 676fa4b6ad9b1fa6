/// @file test_mhe_sawtooth.cpp
/// The shipped `mhe` on the paper's sawtooth (benchmarks/scenarios/paper_sawtooth.yaml,
/// e = 0.8, seven friction levels): every friction window ends inside +-10 % of the true
/// mu_max (all estimates of the last 0.5 s of each window), and the ensemble of checks the
/// issue asks for. The wall-clock budget is off so that the result does not depend on the
/// load of the machine (timing is the micro benchmark's job).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/register.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::mhe {
namespace {

std::unique_ptr<Estimator> shippedMhe() {
  const std::string file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe.yaml";
  YAML::Node root = loadYamlFile(file);
  root["options"]["budget_ms"] = 0;
  EstimatorRegistry registry;
  registerEstimators(registry);
  return registry.build(ConfigMap(root, file));
}

TEST(MheSawtooth, EveryFrictionWindowEndsInsideTenPercent) {
  Scenario sc = Scenario::fromYamlFile(MOTOMU_DATA_DIR "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.setExcitation(0.8);
  const SimulationResult sim = simulate(sc);
  ASSERT_TRUE(sim.log.hasTruth());
  ASSERT_FALSE(sim.stopped_early);
  const std::vector<Sample>& samples = sim.log.samples;
  auto est = shippedMhe();
  std::vector<double> mu(samples.size());
  int failed = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Estimate e = est->update(samples[k]);
    ASSERT_TRUE(std::isfinite(e.mu_max)) << k;
    mu[k] = e.mu_max;
    failed += e.status == EstimateStatus::kFailed;
  }
  EXPECT_EQ(failed, 0);
  // Window ends: the sample before every change of the true mu_max, and the end of the log.
  std::vector<std::size_t> ends;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (sim.log.truth[k].mu_max != sim.log.truth[k - 1].mu_max) ends.push_back(k - 1);
  }
  ends.push_back(samples.size() - 1);
  ASSERT_EQ(ends.size(), 7u);  // seven friction levels in paper_sawtooth
  for (std::size_t end : ends) {
    const double t_end = samples[end].t;
    double worst = 0.0;
    for (std::size_t k = end; k > 0 && samples[k].t > t_end - 0.5; --k) {
      const double truth = sim.log.truth[k].mu_max;
      worst = std::max(worst, std::abs(mu[k] - truth) / truth);
    }
    EXPECT_LE(worst, 0.10) << "window ending at t = " << t_end << " (mu_max "
                           << sim.log.truth[end].mu_max << ", estimate " << mu[end] << ")";
  }
}

/// The shipped `mhe-fitted` without its budget, with the jump test's options (threshold 0: off).
struct JumpOptions {
  double threshold = 0.0;
  int period = 1;
  bool accumulate = false;
};
std::unique_ptr<Estimator> fittedMhe(const JumpOptions& jump) {
  const std::string file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe-fitted.yaml";
  YAML::Node root = loadYamlFile(file);
  root["options"]["budget_ms"] = 0;
  root["options"]["jump_threshold"] = jump.threshold;
  root["options"]["jump_period"] = jump.period;
  root["options"]["jump_accumulate"] = jump.accumulate;
  EstimatorRegistry registry;
  registerEstimators(registry);
  return registry.build(ConfigMap(root, file));
}

/// paper_sawtooth at e = 0.8 whose road drops from LMUX 1.0 to 0.25 at 8 s.
SimulationResult roadDropsAtEightSeconds(double duration) {
  Scenario sc = Scenario::fromYamlFile(MOTOMU_DATA_DIR "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.setExcitation(0.8);
  sc.duration = duration;
  sc.friction = {{0.0, 1.0}, {8.0, 0.25}};
  return simulate(sc);
}

class MheJumpTest : public ::testing::TestWithParam<JumpOptions> {};

TEST_P(MheJumpTest, FindsALargeDownwardStepThatTheWindowMissesAndNothingElse) {
  // The road drops from LMUX 1.0 to 0.25 at 8 s; the rider then uses 0.8 of the new potential,
  // which the model at mu_hat ~ 1.3 sees in its tyres' linear range. Without the test mu_hat
  // stays above twice the road's for seconds; with it the belief is replaced within 1 s.
  // Before the step (8 s of sawtooth at e = 0.8 on the file's road) it never fires, and the
  // second solves leave the estimate as it was.
  const SimulationResult sim = roadDropsAtEightSeconds(11.0);
  ASSERT_FALSE(sim.stopped_early);
  auto plain = fittedMhe(JumpOptions{});
  auto jump = fittedMhe(GetParam());
  const auto& jump_mhe = dynamic_cast<const MheEstimator&>(*jump);
  double plain_at = 0.0, jump_at = 0.0, truth_at = 0.0;
  for (std::size_t k = 0; k < sim.log.samples.size(); ++k) {
    const Sample& s = sim.log.samples[k];
    const Estimate a = plain->update(s);
    const Estimate b = jump->update(s);
    ASSERT_TRUE(std::isfinite(b.mu_max));
    if (s.t < 8.0) {
      ASSERT_EQ(jump_mhe.statistics().jumps, 0) << "false jump at t = " << s.t;
      ASSERT_EQ(a.mu_max, b.mu_max) << s.t;  // the test changes nothing else
    }
    if (std::abs(s.t - 9.0) < 5e-4) {
      plain_at = a.mu_max;
      jump_at = b.mu_max;
      truth_at = sim.log.truth[k].mu_max;
    }
  }
  ASSERT_GT(truth_at, 0.0);
  std::printf("at 9 s: truth %.3f, plain %.3f, jump test %.3f (%ld jumps, %ld tests)\n", truth_at,
              plain_at, jump_at, jump_mhe.statistics().jumps, jump_mhe.statistics().jump_tests);
  EXPECT_GT(plain_at, 2.0 * truth_at);
  EXPECT_NEAR(jump_at, truth_at, 0.15 * truth_at);
  EXPECT_GE(jump_mhe.statistics().jumps, 1);
  EXPECT_GT(jump_mhe.statistics().jump_tests, 0);
}

TEST(MheJumpEvidence, ARestartedWindowStartsWithoutEvidence) {
  // The step of the test above with a threshold never reached: the accumulated evidence grows
  // after the step; a sample gap (0.2 s > max_gap) restarts the window, and the new window
  // starts with none (the evidence of the old window's data is not carried into it).
  const SimulationResult sim = roadDropsAtEightSeconds(10.0);
  ASSERT_FALSE(sim.stopped_early);
  auto est = fittedMhe(JumpOptions{1e4, 5, true});
  const auto& mhe = dynamic_cast<const MheEstimator&>(*est);
  double before_gap = 0.0;
  bool restarted = false;
  for (const Sample& s : sim.log.samples) {
    if (s.t > 9.0 && s.t < 9.2) continue;  // the gap
    const long restarts = mhe.statistics().restarts;
    est->update(s);
    if (s.t < 9.0) before_gap = mhe.statistics().jump_evidence;
    if (mhe.statistics().restarts > restarts) {
      restarted = true;
      EXPECT_EQ(mhe.statistics().jump_evidence, 0.0) << "at t = " << s.t;
    }
  }
  std::printf("evidence before the gap %.2f\n", before_gap);
  EXPECT_TRUE(restarted);
  EXPECT_GT(before_gap, 1.0);
  EXPECT_EQ(mhe.statistics().jumps, 0);
}

INSTANTIATE_TEST_SUITE_P(EverySolveAndAccumulated, MheJumpTest,
                         ::testing::Values(JumpOptions{10.0, 1, false}, JumpOptions{10.0, 5, true}),
                         [](const ::testing::TestParamInfo<JumpOptions>& info) {
                           return info.param.accumulate ? "Accumulated" : "EverySolve";
                         });

}  // namespace
}  // namespace motomu::mhe
