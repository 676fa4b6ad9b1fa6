/// @file test_shipped_conformance.cpp
/// Every shipped estimator config (each file of benchmarks/estimators/, found at run time, so a
/// new config is covered without a line here) through the full registry, on short hostile
/// logs: never a NaN or infinite output, mu_max inside the config's bounds. The longer
/// contract tests (convergence, inform, option errors) run per estimator type in
/// EstimatorConformance (test_ekf_estimators.cpp, test_mhe_estimator.cpp, ...).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "estimator_conformance.hpp"
#include "motomu/estimators/registry.hpp"

namespace motomu::conformance {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> shippedConfigs() {
  std::vector<std::string> names;
  for (const auto& entry :
       fs::directory_iterator(std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

class ShippedEstimatorSafety : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::unique_ptr<Estimator> make() const {
    return estimatorRegistry().buildFromFile(estimatorConfigPath(GetParam()));
  }

  /// Every output finite, mu_max in [0.05, 1.6] (the bounds of every shipped config), sigma
  /// >= 0, t echoed.
  static void expectFinite(const std::vector<Sample>& in, const std::vector<Estimate>& out) {
    ASSERT_EQ(in.size(), out.size());
    int bad = 0;
    for (size_t k = 0; k < out.size() && bad < 5; ++k) {
      const Estimate& e = out[k];
      const bool ok = std::isfinite(e.mu_max) && std::isfinite(e.mu_sigma) && std::isfinite(e.vx) &&
                      std::isfinite(e.omega1) && std::isfinite(e.omega2) && std::isfinite(e.t) &&
                      std::isfinite(e.update_us) && e.mu_max >= 0.05 - 1e-12 &&
                      e.mu_max <= 1.6 + 1e-12 && e.mu_sigma >= 0 &&
                      (!std::isfinite(in[k].t) || e.t == in[k].t);
      if (!ok) {
        ++bad;
        ADD_FAILURE() << "sample " << k << " (t = " << in[k].t << ", ax " << in[k].ax << "): mu "
                      << e.mu_max << " sigma " << e.mu_sigma << " vx " << e.vx << " omega "
                      << e.omega1 << "/" << e.omega2 << " t " << e.t << " status "
                      << toString(e.status);
      }
    }
  }

  static std::vector<Estimate> run(Estimator& est, const std::vector<Sample>& samples) {
    std::vector<Estimate> out;
    out.reserve(samples.size());
    for (const Sample& s : samples) out.push_back(est.update(s));
    return out;
  }
};

TEST(ShippedEstimatorSafetyList, EveryShippedConfigIsListed) {
  // The listing the suite below runs on: at least the configs the README names.
  const std::vector<std::string> names = shippedConfigs();
  for (const char* n : {"ekf-production", "mhe-production", "recommended", "ekf-fused"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_GE(names.size(), 18u);
}

TEST_P(ShippedEstimatorSafety, NanAccelerationSamplesGiveFiniteEstimates) {
  // A NaN a_x in the first sample, in the first few and alone in the middle of a clean run;
  // the same for a NaN in every channel.
  const SimulationResult sim = simulateSawtooth(0.9, 1.5, {{0.0, 1.0}}, 5);
  std::vector<Sample> samples = sim.log.samples;
  for (size_t k : {size_t{0}, size_t{1}, size_t{2}, size_t{700}, size_t{701}, size_t{1200}})
    samples[k].ax = kNaN;
  samples[900].ax = samples[900].omega1 = samples[900].omega2 = kNaN;
  samples[900].T1 = samples[900].T2 = kNaN;
  auto est = make();
  expectFinite(samples, run(*est, samples));
  // A single update with a NaN a_x on a fresh estimator.
  auto fresh = make();
  Sample s = sim.log.samples[0];
  s.ax = kNaN;
  expectFinite({s}, {fresh->update(s)});
}

TEST_P(ShippedEstimatorSafety, CorruptedLogNeverGivesNan) {
  // The conformance fixture's corruption (dropouts, NaN, +-Inf, +-1e9 spikes, a repeated and a
  // NaN time, a gap) on a short log.
  SimulationResult sim = simulateSawtooth(0.9, 3.0, {{1.5, 0.6}}, 7);
  std::vector<Sample> samples = sim.log.samples;
  corruptSamples(&samples);
  auto est = make();
  expectFinite(samples, run(*est, samples));
}

TEST_P(ShippedEstimatorSafety, StandstillAndGarbageGiveFiniteEstimates) {
  std::vector<Sample> samples(1500);
  for (size_t k = 0; k < samples.size(); ++k) {
    Sample& s = samples[k];
    s.t = 1e-3 * static_cast<double>(k);
    // At rest, then wheels stopped with torque, then absurd but finite values.
    const bool garbage = k >= 1000;
    s.ax = garbage ? (k % 2 ? 1e6 : -1e6) : 0.0;
    s.omega1 = garbage ? 1e5 : 0.0;
    s.omega2 = garbage ? -1e5 : 0.0;
    s.T1 = k >= 500 ? -3000.0 : 0.0;
    s.T2 = k >= 500 ? 3000.0 : 0.0;
  }
  auto est = make();
  expectFinite(samples, run(*est, samples));
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedEstimatorSafety, ::testing::ValuesIn(shippedConfigs()),
                         testName);

}  // namespace
}  // namespace motomu::conformance
