/// @file test_start_phase.cpp
/// The suite option random_start_phase: the delay of a seed is deterministic, inside one drive +
/// brake period and a whole number of plant steps; different seeds start at different phases,
/// the same seed bit for bit the same; the runner simulates each case with its delay; the key is
/// strict, off by default, and refused for a scenario without a sawtooth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/summary.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "temp_files.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;

TEST(RandomStartDelay, DeterministicInsideOnePeriodOnThePlantGrid) {
  std::set<double> seen;
  for (long long seed = 0; seed < 40; ++seed) {
    const double d = randomStartDelay(seed, 2.0, 0.001);
    EXPECT_EQ(d, randomStartDelay(seed, 2.0, 0.001)) << seed;
    EXPECT_GE(d, 0.0);
    EXPECT_LT(d, 4.0);
    EXPECT_NEAR(d / 0.001, std::round(d / 0.001), 1e-6) << seed;
    seen.insert(d);
  }
  EXPECT_GE(seen.size(), 38u) << "different seeds start at different phases";
  EXPECT_NE(randomStartDelay(1, 2.0, 0.001), randomStartDelay(2, 2.0, 0.001));
  EXPECT_THROW(randomStartDelay(1, 0.0, 0.001), std::invalid_argument);
  EXPECT_THROW(randomStartDelay(1, 2.0, -1.0), std::invalid_argument);
}

/// A fresh directory in the test's own temporary directory.
fs::path tempDir(const std::string& name) {
  const fs::path d = test_support::testDir() / name;
  fs::create_directories(d);
  return d;
}

/// A 14 s paper sawtooth with the joint EKF, 2 seeds at e = 0.8, and `extra` lines.
std::string writeSuite(const fs::path& dir, const std::string& name, const std::string& extra,
                       const std::string& scenario = "benchmarks/scenarios/paper_sawtooth.yaml") {
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << "name: " << name << "\nscenarios: " << MOTOMU_DATA_DIR << "/" << scenario
                      << "\nestimators: [ekf]\nsweep: [0.8]\nreference_excitation: 0.8\n"
                      << "seeds: 2\nduration_s: 14\ntrace_rate_hz: 50\n"
                      << extra;
  return file.string();
}

TEST(RandomStartPhase, KeyIsStrictAndOffByDefault) {
  const fs::path dir = tempDir("keys");
  EXPECT_FALSE(Suite::fromFile(writeSuite(dir, "plain", "")).random_start_phase);
  EXPECT_TRUE(
      Suite::fromFile(writeSuite(dir, "on", "random_start_phase: true\n")).random_start_phase);
  try {
    Suite::fromFile(writeSuite(dir, "bad", "random_start_phase: maybe\n"));
    ADD_FAILURE() << "a non-boolean value was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("random_start_phase"), std::string::npos) << what;
    EXPECT_NE(what.find(":9"), std::string::npos) << "the key's line: " << what;
  }
  // A scenario without a sawtooth has no phase: refused before any case, naming the key.
  const fs::path braking = dir / "braking.yaml";
  std::ofstream(braking) << "duration: 6.0\nmanoeuvre: {type: braking, excitation: 0.5}\n"
                         << "friction: [{t: 0.0, lambda_mux: 1.0}, {t: 3.0, lambda_mux: 0.5}]\n";
  const fs::path suite = dir / "brake_suite.yaml";
  std::ofstream(suite) << "name: brake_suite\nscenarios: " << braking.string()
                       << "\nestimators: [ekf]\nsweep: [0.5]\nreference_excitation: 0.5\n"
                       << "seeds: 1\nrandom_start_phase: true\n";
  try {
    SuiteRunner runner(Suite::fromFile(suite.string()));
    ADD_FAILURE() << "a braking scenario was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("random_start_phase"), std::string::npos) << what;
    EXPECT_NE(what.find("braking"), std::string::npos) << what;
  }
}

/// A case result's JSON without its wall-clock fields.
std::string withoutTiming(const CaseResult& r) {
  nlohmann::json j = toJson(r);
  for (const char* k : {"compute_s", "replay_s", "simulation_s", "update_us", "solve_us"}) {
    j.erase(k);
  }
  return j.dump();
}

/// mu_hat of the suite's estimator replayed on simulate(sc).
std::vector<double> replay(const Suite& suite, const Scenario& sc) {
  const SimulationResult sim = simulate(sc);
  const EstimatorSpec& spec = suite.estimators.front();
  auto est = estimatorRegistry().build(ConfigMap(spec.config, spec.file, spec.prefix));
  std::vector<double> mu_hat;
  for (const Sample& s : sim.log.samples) mu_hat.push_back(est->update(s).mu_max);
  return mu_hat;
}

TEST(RandomStartPhase, EachSeedItsPhaseTheSameSeedBitForBit) {
  const fs::path dir = tempDir("run");
  const Suite suite = Suite::fromFile(writeSuite(dir, "phase", "random_start_phase: true\n"));
  SuiteRunner runner(suite);
  const std::vector<CaseSpec> cases = enumerateCases(runner.info());
  ASSERT_EQ(cases.size(), 2u);  // 1 excitation x 2 seeds x 1 estimator
  const Scenario a = runner.caseScenario(cases[0]), b = runner.caseScenario(cases[1]);
  EXPECT_NE(a.manoeuvre.sawtooth.start_delay, b.manoeuvre.sawtooth.start_delay);
  EXPECT_EQ(a.manoeuvre.sawtooth.start_delay,
            runner.caseScenario(cases[0]).manoeuvre.sawtooth.start_delay);
  EXPECT_EQ(a.manoeuvre.sawtooth.start_delay, randomStartDelay(cases[0].seed, 2.0, a.plant.step));
  EXPECT_EQ(a.manoeuvre.sawtooth.ramp_friction, RampFriction::kLowest);
  // Each case is simulated with its own delay ...
  const std::vector<CaseResult> first = runner.runTask({cases[0]});
  const std::vector<CaseResult> second = runner.runTask({cases[1]});
  const std::vector<CaseResult> again = runner.runTask({cases[0]});
  ASSERT_TRUE(first[0].ok) << first[0].message;
  EXPECT_EQ(withoutTiming(first[0]), withoutTiming(again[0])) << "same seed, same result";
  const std::vector<double> t_hat = replay(suite, a);
  Scenario undelayed = a;
  undelayed.manoeuvre.sawtooth.start_delay = 0.0;
  EXPECT_NE(t_hat, replay(suite, undelayed));
  std::vector<double> t, mu_true;
  const SimulationResult sim = simulate(a);
  for (std::size_t k = 0; k < sim.log.samples.size(); ++k) {
    t.push_back(sim.log.samples[k].t);
    mu_true.push_back(sim.log.truth[k].mu_max);
  }
  const RunMetrics m =
      computeRunMetrics(t, mu_true, t_hat, runner.info().scenarios[0].step_times, suite.metrics);
  ASSERT_TRUE(m.rmse && first[0].metrics.rmse);
  EXPECT_EQ(*first[0].metrics.rmse, *m.rmse);  // bit for bit: the delayed simulation
  // ... the friction steps stay the scenario's (the same step times for every seed).
  EXPECT_EQ(runner.info().scenarios[0].step_times, std::vector<double>{12.0});
  EXPECT_NE(withoutTiming(first[0]), withoutTiming(second[0]));
}

TEST(RandomStartPhase, OffIsTheRunWithoutTheKey) {
  const fs::path dir = tempDir("off");
  const Suite plain = Suite::fromFile(writeSuite(dir, "plain", ""));
  const Suite off = Suite::fromFile(writeSuite(dir, "plain", "random_start_phase: false\n"));
  SuiteRunner runner(off);
  const CaseSpec c = enumerateCases(runner.info()).front();
  EXPECT_EQ(runner.caseScenario(c).manoeuvre.sawtooth.start_delay, 0.0);
  EXPECT_EQ(runner.caseScenario(c).manoeuvre.sawtooth.ramp_friction, RampFriction::kEnd);
  RunOptions o;
  o.figures = false;
  o.jobs = 1;
  o.out_dir = (dir / "a").string();
  const RunOutput ra = runSuite(plain, o);
  o.out_dir = (dir / "b").string();
  const RunOutput rb = runSuite(off, o);
  EXPECT_EQ(stripTiming(ra.summary), stripTiming(rb.summary));
  EXPECT_FALSE(ra.summary["settings"]["random_start_phase"].get<bool>());
}

}  // namespace
}  // namespace motomu::harness
