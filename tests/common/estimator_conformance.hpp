#pragma once
/// @file estimator_conformance.hpp
/// The conformance tests every motomu estimator must pass (ekf-paper, ekf, mhe, ...), as a
/// value-parameterised GoogleTest fixture. It only uses the estimator contract
/// (estimation/estimator.hpp), the factory format (type/name/model/options) and the plant
/// simulation (simulation/), so any component's test executable can run it.
///
/// The fixture and its helpers are compiled once into motomu_test_support; the TEST_Ps live in
/// estimator_conformance_tests.cpp, an object library (motomu_test_conformance) that
/// tests/CMakeLists.txt links only into the executables that instantiate the suite. Either half
/// alone fails the run: TEST_Ps never instantiated, or an instantiation without TEST_Ps, is a
/// failing GoogleTestVerification test. Several files of one executable may instantiate it,
/// each with its own prefix. How to plug an estimator in:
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
SimulationResult simulateSawtooth(double e, double duration,
                                  const std::vector<FrictionStep>& friction, std::uint64_t seed);

/// Corrupts a log in place: dropouts, NaN, +-Inf, +-1e9 spikes, bad torques, a repeated and a
/// NaN time stamp, a 0.2 s gap (deterministic). Returns the indices of the measurement spikes
/// that are still before the gap.
std::vector<size_t> corruptSamples(std::vector<Sample>* samples);

class EstimatorConformance : public ::testing::TestWithParam<ConformanceCase> {
 protected:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// The case's config file with options[key] replaced by `value` (YAML text).
  ConfigMap configWith(const std::string& key = "", const std::string& value = "") const;
  std::unique_ptr<Estimator> make() const { return GetParam().build(configWith()); }

  static std::vector<Estimate> run(Estimator& est, const std::vector<Sample>& samples);

  /// Every output finite, mu_max in bounds, sigma and update_us >= 0, t echoed.
  void expectSane(const std::vector<Sample>& samples, const std::vector<Estimate>& est) const;

  /// End-of-window check: inside the band at the last sample before each friction change
  /// and at the end of the log.
  void expectInsideAtWindowEnds(const SimulationResult& sim, const std::vector<Estimate>& est,
                                const std::string& what) const;

  static std::vector<size_t> corrupt(std::vector<Sample>* samples) {
    return corruptSamples(samples);
  }
};

}  // namespace motomu::conformance
