/// @file test_full_information.cpp
/// The offline reference `full-information`: options, registry traits and the defining property: inside its window the
/// estimate does not depend on any arrival-cost setting (the problem is the full one). Its
/// estimator contract is checked with the shared fixture in test_mhe_estimator.cpp.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "default_model.hpp"
#include "estimator_conformance.hpp"  // simulateSawtooth
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/mhe/full_information.hpp"
#include "motomu/mhe/register.hpp"

namespace motomu {

namespace mhe {
namespace {

using test_support::perWheelModel;

FullInformationOptions readOptions(const std::string& yaml) {
  const ConfigMap map(YAML::Load(yaml), "fi.yaml", "options");
  FullInformationOptions o = FullInformationOptions::fromConfig(map);
  map.finish();
  return o;
}

TEST(FullInformationOptions, WindowGivesTheNodeCountAndNoBudget) {
  const FullInformationOptions o = readOptions("{window_s: 12, rate: 25}");
  EXPECT_EQ(o.mhe.horizon, 300);
  EXPECT_EQ(o.windowOptions().horizon, 300);
  EXPECT_EQ(o.mhe.ipopt.budget_ms, 0.0);                                // offline
  EXPECT_EQ(readOptions("{window_s: 0.5, rate: 25}").mhe.horizon, 13);  // ceil(12.5)
  EXPECT_EQ(readOptions("{window_s: 20, rate: 25}").mhe.horizon, 500);
  EXPECT_EQ(readOptions("{window_s: 1, budget_ms: 5}").mhe.ipopt.budget_ms, 5.0);
  bool has_window = false, has_horizon = false;
  for (const NumericOption& n : FullInformationOptions::numericOptions()) {
    has_window |= n.key == "window_s";
    has_horizon |= n.key == "horizon";
  }
  EXPECT_TRUE(has_window);
  EXPECT_FALSE(has_horizon);
}

TEST(FullInformationOptions, ErrorsNameFileLineAndKey) {
  auto expectError = [](const std::string& yaml, const std::string& key) {
    try {
      readOptions(yaml);
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fi.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expectError("{horizon: 20}", "options.horizon");
  expectError("{window_s: 30, rate: 25}", "options.window_s");  // 750 nodes
  expectError("{window_s: -1}", "options.window_s");
  expectError("{window_s: 12, rate: 100}", "options.window_s");  // 1200 nodes
  expectError("{windw_s: 12}", "windw_s");
}

TEST(FullInformation, RegistryMarksItOfflineAndHeavy) {
  EstimatorRegistry registry;
  registerEstimators(registry);
  const std::string file = MOTOMU_DATA_DIR "/benchmarks/estimators/full-information.yaml";
  const ConfigMap config(loadYamlFile(file), file);
  const EstimatorTraits fi = registry.traits(config);
  EXPECT_FALSE(fi.real_time);
  const ConfigMap mhe(YAML::Load("{type: mhe}"), "<mhe>");
  EXPECT_TRUE(registry.traits(mhe).real_time);
  EXPECT_GT(fi.relative_cost, registry.traits(mhe).relative_cost);
  auto est = registry.build(ConfigMap(loadYamlFile(file), file));
  EXPECT_EQ(est->name(), "full-information");
}

/// A 3 s sawtooth at e = 0.9 with a friction step at 1.5 s.
std::vector<Sample> shortLog() {
  return conformance::simulateSawtooth(0.9, 3.0, {{1.5, 0.6}}, 5).log.samples;
}

std::vector<Estimate> runWith(const std::string& yaml, const std::vector<Sample>& samples) {
  FullInformationEstimator est(perWheelModel(), readOptions(yaml));
  std::vector<Estimate> out;
  for (const Sample& s : samples) out.push_back(est.update(s));
  return out;
}

double maxMuDifference(const std::vector<Estimate>& a, const std::vector<Estimate>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k].mu_max - b[k].mu_max));
  return d;
}

TEST(FullInformation, InsideItsWindowTheArrivalCostDoesNotMatter) {
  // The window (4 s) holds the whole 3 s log: every node's problem starts at the initial
  // prior, so the arrival-cost update (filtered or smoothed mean) never enters.
  const std::vector<Sample> samples = shortLog();
  const std::string base = "{window_s: 4, rate: 25, ipopt: {tol: 1.0e-3, acceptable_tol: 1.0e-2}";
  const auto filtered = runWith(base + ", arrival_mean: filtered}", samples);
  const auto smoothed = runWith(base + ", arrival_mean: smoothed}", samples);
  EXPECT_EQ(maxMuDifference(filtered, smoothed), 0.0);
  // A short window does drop data into the arrival cost: then the two differ (the check
  // above can fail).
  const std::string shortw =
      "{window_s: 0.2, rate: 25, ipopt: {tol: 1.0e-3, acceptable_tol: 1.0e-2}";
  const auto filtered_short = runWith(shortw + ", arrival_mean: filtered}", samples);
  const auto smoothed_short = runWith(shortw + ", arrival_mean: smoothed}", samples);
  EXPECT_GT(maxMuDifference(filtered_short, smoothed_short), 1e-3);
}

TEST(FullInformation, FollowsTheStepAtLeastAsWellAsTheShortWindow) {
  // After the step (1.37 -> 0.82 at 1.5 s) at e = 0.9 the reference is in the +-10 % band by
  // the end, and its error at the end is no larger than the 0.2 s window's.
  const std::vector<Sample> samples =
      conformance::simulateSawtooth(0.9, 6.0, {{2.0, 0.6}}, 9).log.samples;
  const double truth = 0.6 * 1.3686683197831964;
  const auto full = runWith("{window_s: 8, rate: 25}", samples);
  const auto shortw = runWith("{window_s: 0.2, rate: 25}", samples);
  const double e_full = std::abs(full.back().mu_max - truth);
  EXPECT_LT(e_full, 0.1 * truth);
  EXPECT_LE(e_full, std::abs(shortw.back().mu_max - truth) + 0.01);
  for (const Estimate& e : full) {
    EXPECT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.mu_sigma));
  }
}

}  // namespace
}  // namespace mhe
}  // namespace motomu
