/// @file test_mhe_sawtooth.cpp
/// The shipped `mhe` on the paper's sawtooth (benchmarks/scenarios/paper_sawtooth.yaml,
/// e = 0.8, seven friction levels): every friction window ends inside +-10 % of the true
/// mu_max (all estimates of the last 0.5 s of each window), and the ensemble of checks the
/// issue asks for. The wall-clock budget is off so that the result does not depend on the
/// load of the machine (timing is the micro benchmark's job).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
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

}  // namespace
}  // namespace motomu::mhe
