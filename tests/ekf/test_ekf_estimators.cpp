/// @file test_ekf_estimators.cpp
/// ekf-paper and ekf behind the estimator contract: the shared conformance fixture, the
/// paper_sawtooth acceptance run (e = 0.8, every friction window ends inside +-10 %), the
/// switching rules, degraded operation and configuration errors.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "estimator_conformance.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/wrappers/aligned_estimator.hpp"

namespace motomu::conformance {
namespace {

std::string configFile(const std::string& name) {
  return std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators/" + name + ".yaml";
}

std::unique_ptr<Estimator> buildEkf(const ConfigMap& config) {
  EstimatorRegistry registry;
  ekf::registerEstimators(registry);
  return registry.build(config);
}

ConformanceCase ekfCase(const std::string& type) {
  ConformanceCase c;
  c.name = type == "ekf" ? "joint" : "paper";
  c.config_file = configFile(type);
  c.build = buildEkf;
  c.bad_options = {{"q_mu", "-1"},           {"sigma_ax", "0"},        {"mu_lower", "2.0"},
                   {"mu0", "abc"},           {"gate_chi2", "0.5"},     {"max_substeps", "2.5"},
                   {"stiffness_limit", "3"}, {"hold_random_walk", "7"}};
  if (type == "ekf-paper") c.bad_options.push_back({"torque_off", "100"});
  return c;
}

/// The joint EKF with the accelerometer offset as a state.
ConformanceCase offsetCase() {
  ConformanceCase c = ekfCase("ekf");
  c.name = "joint_ax_offset";
  c.config_file = std::string(MOTOMU_TEST_DATA_DIR) + "/ekf/ekf_ax_offset.yaml";
  return c;
}

/// The joint EKF with every sensor and road error as a state.
ConformanceCase errorStatesCase() {
  ConformanceCase c = ekfCase("ekf");
  c.name = "joint_error_states";
  c.config_file = std::string(MOTOMU_TEST_DATA_DIR) + "/ekf/ekf_error_states.yaml";
  return c;
}

/// The joint EKF behind the measurement alignment (aligned_estimator.hpp). Its statuses come
/// D = 5 ms after the samples they belong to, so a spike shows a few samples late.
ConformanceCase alignedCase() {
  ConformanceCase c = ekfCase("ekf");
  c.name = "aligned_joint";
  c.config_file = std::string(MOTOMU_TEST_DATA_DIR) + "/ekf/aligned_ekf.yaml";
  c.build = [](const ConfigMap& config) {
    EstimatorRegistry registry;
    ekf::registerEstimators(registry);
    registerAlignedEstimator(registry);
    return registry.build(config);
  };
  c.options_path = {"inner", "options"};
  c.reports_every_spike = false;
  return c;
}

INSTANTIATE_TEST_SUITE_P(Ekf, EstimatorConformance,
                         ::testing::Values(ekfCase("ekf-paper"), ekfCase("ekf"), offsetCase(),
                                           errorStatesCase(), alignedCase()),
                         conformanceCaseName);

/// The paper_sawtooth log at e = 0.8 (seed 1), simulated once.
const SimulationResult& paperSawtooth() {
  static const SimulationResult sim = [] {
    Scenario s = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                        "/benchmarks/scenarios/paper_sawtooth.yaml");
    s.setExcitation(0.8);
    return simulate(s);
  }();
  return sim;
}

class PaperSawtooth : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperSawtooth, EveryFrictionWindowEndsInsideTenPercent) {
  const SimulationResult& sim = paperSawtooth();
  ASSERT_TRUE(sim.log.hasTruth());
  ASSERT_FALSE(sim.stopped_early);
  auto est = EstimatorRegistry{};
  ekf::registerEstimators(est);
  auto estimator = est.buildFromFile(configFile(GetParam()));
  const auto& samples = sim.log.samples;
  const auto& truth = sim.log.truth;
  int windows = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    const Estimate e = estimator->update(samples[k]);
    const bool window_end = k + 1 == samples.size() || truth[k + 1].mu_max != truth[k].mu_max;
    if (!window_end) continue;
    ++windows;
    EXPECT_NEAR(e.mu_max, truth[k].mu_max, 0.10 * truth[k].mu_max)
        << GetParam() << ": window ending at t = " << samples[k].t << " (true mu_max "
        << truth[k].mu_max << ")";
  }
  EXPECT_EQ(windows, static_cast<int>(sim.friction_steps.size()) + 1);
  EXPECT_GE(windows, 7);
}

INSTANTIATE_TEST_SUITE_P(Ekf, PaperSawtooth, ::testing::Values("ekf-paper", "ekf"),
                         [](const auto& info) {
                           return std::string(info.param == "ekf" ? "joint" : "paper");
                         });

TEST(EkfConfig, ShippedFilesRepeatTheDefaults) {
  // The shipped YAML files list every option with its built-in default.
  for (const std::string type : {"ekf-paper", "ekf"}) {
    const ConfigMap file(loadYamlFile(configFile(type)), configFile(type));
    const ekf::EkfVariant variant =
        type == "ekf" ? ekf::EkfVariant::kJoint : ekf::EkfVariant::kSwitching;
    const ekf::EkfOptions read = ekf::EkfOptions::fromConfig(file.map("options"), variant);
    const ekf::EkfOptions defaults = ekf::EkfOptions::defaults(variant);
    EXPECT_EQ(read.q_vx, defaults.q_vx) << type;
    EXPECT_EQ(read.q_omega, defaults.q_omega) << type;
    EXPECT_EQ(read.q_mu, defaults.q_mu) << type;
    EXPECT_EQ(read.sigma_ax, defaults.sigma_ax) << type;
    EXPECT_EQ(read.sigma_omega1, defaults.sigma_omega1) << type;
    EXPECT_EQ(read.sigma_omega2, defaults.sigma_omega2) << type;
    EXPECT_EQ(read.mu0, defaults.mu0) << type;
    EXPECT_EQ(read.mu_sigma0, defaults.mu_sigma0) << type;
    EXPECT_EQ(read.gate_chi2, defaults.gate_chi2) << type;
    EXPECT_EQ(read.gate_reset, defaults.gate_reset) << type;
    EXPECT_EQ(read.v_hold, defaults.v_hold) << type;
    EXPECT_EQ(read.mu_lower, defaults.mu_lower) << type;
    EXPECT_EQ(read.mu_upper, defaults.mu_upper) << type;
    EXPECT_EQ(read.loads, defaults.loads) << type;
    EXPECT_EQ(read.load_floor, defaults.load_floor) << type;
  }
}

TEST(EkfConfig, ErrorsNameFileLineAndKey) {
  EstimatorRegistry registry;
  ekf::registerEstimators(registry);
  auto build = [&](const std::string& yaml) {
    return registry.build(ConfigMap(YAML::Load(yaml), "test.yaml"));
  };
  try {
    build("type: ekf\nmodel: {simplified_mf: {}}\noptions:\n  q_mu: 0.01\n  sigma_ax: -2\n");
    FAIL() << "accepted a negative sigma_ax";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "options.sigma_ax");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("test.yaml:5"), std::string::npos) << e.what();
  }
  // Cross-field rule: the message names the key and says why.
  try {
    build(
        "type: ekf-paper\nmodel: {simplified_mf: {}}\noptions: {torque_on: 1.0, torque_off: "
        "3.0}\n");
    FAIL() << "accepted torque_off > torque_on";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "options.torque_off");
    EXPECT_NE(std::string(e.what()).find("torque_on"), std::string::npos) << e.what();
  }
  // ekf-paper's switching keys are not options of the joint filter.
  EXPECT_THROW(build("type: ekf\nmodel: {simplified_mf: {}}\noptions: {torque_on: 5.0}\n"),
               InputError);
  // validate() on a programmatic options struct.
  ekf::EkfOptions o;
  o.mu0 = 3.0;
  try {
    o.validate(ekf::EkfVariant::kJoint);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "options.mu0");
  }
}

}  // namespace
}  // namespace motomu::conformance
