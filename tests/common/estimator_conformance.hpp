#pragma once
/// @file estimator_conformance.hpp
/// The conformance tests every motomu estimator must pass (ekf-paper, ekf, mhe, ...), as a
/// value-parameterised GoogleTest fixture. It only uses the estimator contract
/// (estimation/estimator.hpp), the factory format (type/name/model/options) and the plant
/// simulation (simulation/), so any component's test executable can run it.
///
/// How to plug an estimator in (in any test .cpp: the TEST_Ps live in estimator_conformance.cpp,
/// which every test executable compiles, so several files of one executable may instantiate the
/// suite, each with its own prefix):
///
///   #include "estimator_conformance.hpp"
///   #include "motomu/mhe/register.hpp"
///   namespace motomu::conformance {
///   ConformanceCase mheCase() {
///     ConformanceCase c;
///     c.name = "mhe";
///     c.config_file = MOTOMU_DATA_DIR "/benchmarks/estimators/mhe.yaml";
///     c.build = [](const ConfigMap& config) {          // whole estimator config node
///       EstimatorRegistry registry;
///       mhe::registerEstimators(registry);
///       return registry.build(config);
///     };
///     c.bad_options = {{"horizon", "-3"}, {"mu_lower", "2.0"}};  // key, bad YAML value
///     return c;
///   }
///   INSTANTIATE_TEST_SUITE_P(Mhe, EstimatorConformance, ::testing::Values(mheCase()),
///                            conformanceCaseName);
///   }  // namespace motomu::conformance
///
/// The tests (each on logs simulated here from Scenario::defaults(), deterministic seeds):
///  - NeverNanOnCorruptedLog: dropouts of every channel, NaN, +-Inf and +-1e9 spikes in the
///    measurements and torques, a repeated time stamp, a NaN time and a 0.2 s gap; every
///    output finite, mu_max inside [mu_lo, mu_hi], t echoed, spikes reported (status != ok;
///    `reports_every_spike = false` for an estimator that decimates the samples).
///  - RecoversAfterCorruption: on that corrupted (e = 0.9) log the estimate still ends
///    inside the band of the true mu_max.
///  - BoundsHoldOnAdversarialLog: random garbage in every channel keeps mu_max in bounds,
///    all outputs finite.
///  - ConvergesOnCleanHighExcitationLog: e = 0.9 sawtooth with a step lambda_mux 1.0 -> 0.5;
///    the estimate is inside +-band of the true mu_max at the end of both friction windows.
///  - StandstillIsHeldAndFinite: a bike at rest (noise only): finite, in bounds, mu_max not
///    moved by more than `standstill_drift`, and (if expects_hold_status) status `hold`.
///  - DeterministicAndCausal: two runs give identical estimates, and a run on a prefix of the
///    log gives the same estimates as the full run on that prefix.
///  - InformStartsFromPriorAndRefines: Estimator::inform before the first sample sets the
///    first estimate; in a run (e = 0.9, lambda_mux 1.0 -> 0.5 at 5 s) a wrong prior (0.3,
///    sigma 0.3) at the step is the next estimate (the last sample repeated), its sigma is wider
///    than before, and the
///    measurements pull the estimate into the band of the truth by the end; a prior outside
///    the bounds is clamped; bad arguments throw std::invalid_argument; never NaN.
///  - BadOptionsNameTheKey: each bad option and an unknown option key throw InputError whose
///    message names the key.
///  - OptionErrorsHaveFileLineAndFullKey: a range error and a cross-field error (mu_lower >
///    mu_upper) both read "FILE:LINE: key 'options.KEY'".
///  - SampleGapsAreReported: samples 1 s apart restart the estimator every update; no row after
///    the first says ok.
///  - MissingTorqueHoldsMuAndGrowsSigma: T_2 NaN from t = 1 s on: after max_gap the status is
///    hold, mu_max stays where it was and its sigma grows (never shrinks).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::conformance {

/// One estimator under test.
struct ConformanceCase {
  std::string name;         ///< test-name suffix (letters, digits, '_')
  std::string config_file;  ///< its estimator config file (type/name/model/options)
  /// Builds the estimator from a whole config node (as EstimatorRegistry::build).
  std::function<std::unique_ptr<Estimator>(const ConfigMap& config)> build;
  /// Options with a bad value (key, YAML text of the value): each must throw InputError
  /// naming the key.
  std::vector<std::pair<std::string, std::string>> bad_options;
  double mu_lo = 0.05, mu_hi = 1.6;  ///< the bounds the estimator is configured with
  double band = 0.10;                ///< convergence band (relative)
  bool expects_hold_status = true;   ///< reports `hold` at standstill
  double standstill_drift = 0.05;    ///< max |mu change| over a standstill log
  /// Every measurement spike shows in the status of its sample (status != ok). An estimator
  /// that decimates (uses only some samples) may set this false; NaN/bounds still apply.
  bool reports_every_spike = true;
  /// Where the options mapping lives in the config (a wrapper's inner estimator:
  /// {"inner", "options"}).
  std::vector<std::string> options_path{"options"};
};

/// Readable parameter in test failure messages.
inline void PrintTo(const ConformanceCase& c, std::ostream* os) {
  *os << c.name << " (" << c.config_file << ")";
}

inline std::string conformanceCaseName(const ::testing::TestParamInfo<ConformanceCase>& info) {
  return info.param.name;
}

/// A sawtooth log from the shipped defaults: e, duration, friction steps, seed.
inline SimulationResult simulateSawtooth(double e, double duration,
                                         const std::vector<FrictionStep>& friction,
                                         std::uint64_t seed) {
  Scenario s = Scenario::defaults();
  s.duration = duration;
  s.friction = friction;
  s.seed = seed;
  s.setExcitation(e);
  s.validate();
  return simulate(s);
}

class EstimatorConformance : public ::testing::TestWithParam<ConformanceCase> {
 protected:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// The case's config file with options[key] replaced by `value` (YAML text).
  ConfigMap configWith(const std::string& key = "", const std::string& value = "") const {
    YAML::Node root = loadYamlFile(GetParam().config_file);
    if (!key.empty()) {
      YAML::Node node = root;
      for (const std::string& k : GetParam().options_path) node.reset(node[k]);
      node[key] = YAML::Load(value);
    }
    return ConfigMap(root, GetParam().config_file);
  }
  std::unique_ptr<Estimator> make() const { return GetParam().build(configWith()); }

  static std::vector<Estimate> run(Estimator& est, const std::vector<Sample>& samples) {
    std::vector<Estimate> out;
    out.reserve(samples.size());
    for (const Sample& s : samples) out.push_back(est.update(s));
    return out;
  }

  void expectSane(const std::vector<Sample>& samples, const std::vector<Estimate>& est) const {
    const ConformanceCase& c = GetParam();
    ASSERT_EQ(samples.size(), est.size());
    int bad = 0;
    for (size_t k = 0; k < est.size() && bad < 5; ++k) {
      const Estimate& e = est[k];
      const bool finite = std::isfinite(e.mu_max) && std::isfinite(e.mu_sigma) &&
                          std::isfinite(e.vx) && std::isfinite(e.omega1) &&
                          std::isfinite(e.omega2) && std::isfinite(e.update_us) &&
                          std::isfinite(e.t);
      const bool in_bounds = e.mu_max >= c.mu_lo - 1e-12 && e.mu_max <= c.mu_hi + 1e-12;
      const bool sigma_ok = e.mu_sigma >= 0.0 && e.update_us >= 0.0;
      const bool t_ok = !std::isfinite(samples[k].t) || e.t == samples[k].t;
      if (!(finite && in_bounds && sigma_ok && t_ok)) {
        ++bad;
        ADD_FAILURE() << "sample " << k << " (t = " << samples[k].t << "): mu " << e.mu_max
                      << " sigma " << e.mu_sigma << " vx " << e.vx << " omega " << e.omega1 << "/"
                      << e.omega2 << " t " << e.t << " update_us " << e.update_us << " status "
                      << toString(e.status);
      }
    }
  }

  /// End-of-window check: inside the band at the last sample before each friction change
  /// and at the end of the log.
  void expectInsideAtWindowEnds(const SimulationResult& sim, const std::vector<Estimate>& est,
                                const std::string& what) const {
    const auto& truth = sim.log.truth;
    ASSERT_TRUE(sim.log.hasTruth());
    for (size_t k = 1; k <= truth.size(); ++k) {
      if (k < truth.size() && truth[k].mu_max == truth[k - 1].mu_max) continue;
      const double mu = truth[k - 1].mu_max;
      EXPECT_NEAR(est[k - 1].mu_max, mu, GetParam().band * mu)
          << what << ": window ending at t = " << sim.log.samples[k - 1].t;
    }
  }

  /// The corrupted log: dropouts, NaN, +-Inf, +-1e9 spikes, bad torques, a repeated and a
  /// NaN time stamp, a 0.2 s gap. Returns the indices of the spike samples.
  static std::vector<size_t> corrupt(std::vector<Sample>* samples) {
    std::mt19937 rng(12345);
    std::vector<Sample>& s = *samples;
    std::vector<size_t> spikes;
    auto field = [](Sample& x, int c) -> double& {
      switch (c) {
        case 0:
          return x.ax;
        case 1:
          return x.omega1;
        case 2:
          return x.omega2;
        case 3:
          return x.T1;
        default:
          return x.T2;
      }
    };
    const size_t n = s.size();
    // Random single-channel NaN (0.5 % of the values).
    std::uniform_int_distribution<size_t> pick(10, n - 10);
    for (size_t i = 0; i < n / 200; ++i) field(s[pick(rng)], static_cast<int>(i % 5)) = kNaN;
    // Dropouts: every channel NaN for 50 samples, three times; one channel for 300 samples.
    for (size_t start : {n / 7, n / 3, (2 * n) / 3}) {
      for (size_t k = start; k < start + 50 && k < n; ++k) {
        for (int c = 0; c < 5; ++c) field(s[k], c) = kNaN;
      }
    }
    for (size_t k = n / 2; k < n / 2 + 300 && k < n; ++k) s[k].omega1 = kNaN;
    // Spikes in the measurements: +-Inf and +-1e9, isolated.
    const double values[] = {kInf, -kInf, 1e9, -1e9};
    for (size_t i = 0; i < 40; ++i) {
      const size_t k = pick(rng);
      field(s[k], static_cast<int>(i % 3)) = values[i % 4];
      spikes.push_back(k);
    }
    // Torque spikes.
    for (size_t i = 0; i < 8; ++i) field(s[pick(rng)], 3 + static_cast<int>(i % 2)) = values[i % 4];
    // A repeated time stamp, a NaN time and a 0.2 s gap (samples removed).
    s[n / 5].t = s[n / 5 - 1].t;
    s[n / 4].t = kNaN;
    s.erase(s.begin() + static_cast<long>((3 * n) / 4),
            s.begin() + static_cast<long>((3 * n) / 4 + 200));
    // The erase shifted later spike indices; keep only those before it.
    std::vector<size_t> kept;
    for (size_t k : spikes) {
      if (k < (3 * n) / 4) kept.push_back(k);
    }
    return kept;
  }
};

}  // namespace motomu::conformance
