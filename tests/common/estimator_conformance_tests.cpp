/// @file estimator_conformance_tests.cpp
/// The conformance tests (described in estimator_conformance.hpp): the object library
/// motomu_test_conformance, linked only into the test executables that instantiate
/// EstimatorConformance (tests/CMakeLists.txt). Never instantiated, they fail the run.
#include "estimator_conformance.hpp"

namespace motomu::conformance {

TEST_P(EstimatorConformance, NeverNanOnCorruptedLog) {
  SimulationResult sim = simulateSawtooth(0.9, 24.0, {{12.0, 0.6}}, 7);
  std::vector<Sample> samples = sim.log.samples;
  const std::vector<size_t> spikes = corrupt(&samples);
  auto est = make();
  const std::vector<Estimate> out = run(*est, samples);
  expectSane(samples, out);
  // Every measurement spike is rejected or reported: the status is never plain ok there.
  if (GetParam().reports_every_spike) {
    int reported = 0;
    for (size_t k : spikes) reported += out[k].status != EstimateStatus::kOk;
    EXPECT_EQ(reported, static_cast<int>(spikes.size()));
  }
}

TEST_P(EstimatorConformance, RecoversAfterCorruption) {
  SimulationResult sim = simulateSawtooth(0.9, 24.0, {{12.0, 0.6}}, 7);
  std::vector<Sample> samples = sim.log.samples;
  corrupt(&samples);
  auto est = make();
  const std::vector<Estimate> out = run(*est, samples);
  const double mu = sim.log.truth.back().mu_max;
  EXPECT_NEAR(out.back().mu_max, mu, GetParam().band * mu);
}

TEST_P(EstimatorConformance, BoundsHoldOnAdversarialLog) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ax(-30.0, 30.0), w(-20.0, 300.0), t1(-3000.0, 100.0),
      t2(-200.0, 3000.0), u01(0.0, 1.0);
  std::vector<Sample> samples(4000);
  for (size_t k = 0; k < samples.size(); ++k) {
    Sample& s = samples[k];
    s.t = 1e-3 * static_cast<double>(k);
    s.ax = ax(rng);
    s.omega1 = w(rng);
    s.omega2 = w(rng);
    s.T1 = t1(rng);
    s.T2 = t2(rng);
    // Long stretches that push mu_max hard: huge acceleration with wheels at zero slip, and
    // locked wheels with large torques.
    if (k > 1000 && k < 1500) {
      s.ax = 25.0;
      s.omega1 = s.omega2 = 70.0;
      s.T2 = 2500.0;
    }
    if (k > 2000 && k < 2500) {
      s.ax = 0.0;
      s.omega1 = 0.0;
      s.omega2 = 200.0 * u01(rng);
    }
  }
  auto est = make();
  expectSane(samples, run(*est, samples));
}

TEST_P(EstimatorConformance, ConvergesOnCleanHighExcitationLog) {
  const SimulationResult sim = simulateSawtooth(0.9, 24.0, {{12.0, 0.5}}, 3);
  auto est = make();
  const std::vector<Estimate> out = run(*est, sim.log.samples);
  expectSane(sim.log.samples, out);
  expectInsideAtWindowEnds(sim, out, "clean e = 0.9");
}

TEST_P(EstimatorConformance, StandstillIsHeldAndFinite) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<Sample> samples(2000);
  for (size_t k = 0; k < samples.size(); ++k) {
    samples[k] = {1e-3 * static_cast<double>(k), 0.0, 0.0, noise(rng), noise(rng), noise(rng)};
  }
  auto est = make();
  const std::vector<Estimate> out = run(*est, samples);
  expectSane(samples, out);
  EXPECT_LE(std::abs(out.back().mu_max - out.front().mu_max), GetParam().standstill_drift);
  if (GetParam().expects_hold_status) {
    int hold = 0;
    for (const Estimate& e : out) hold += e.status == EstimateStatus::kHold;
    EXPECT_GE(hold, static_cast<int>(out.size()) * 9 / 10);
  }
}

TEST_P(EstimatorConformance, DeterministicAndCausal) {
  const SimulationResult sim = simulateSawtooth(0.8, 6.0, {{3.0, 0.7}}, 11);
  const std::vector<Sample>& samples = sim.log.samples;
  auto a = make();
  auto b = make();
  auto c = make();
  const std::vector<Estimate> ra = run(*a, samples), rb = run(*b, samples);
  const std::vector<Sample> prefix(samples.begin(), samples.begin() + samples.size() / 2);
  const std::vector<Estimate> rc = run(*c, prefix);
  for (size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(ra[k].mu_max, rb[k].mu_max) << "run-to-run difference at sample " << k;
    ASSERT_EQ(ra[k].vx, rb[k].vx) << "run-to-run difference at sample " << k;
    if (k < prefix.size()) {
      ASSERT_EQ(ra[k].mu_max, rc[k].mu_max) << "estimate at " << k << " depends on the future";
    }
  }
}

TEST_P(EstimatorConformance, InformStartsFromPriorAndRefines) {
  const ConformanceCase& c = GetParam();
  const SimulationResult sim = simulateSawtooth(0.9, 12.0, {{5.0, 0.5}}, 21);
  const std::vector<Sample>& samples = sim.log.samples;
  // Before the first sample: the prior is the first estimate.
  {
    auto est = make();
    est->inform(0.0, 0.7, 0.2);
    const Estimate first = est->update(samples.front());
    EXPECT_NEAR(first.mu_max, 0.7, 1e-9);
    EXPECT_NEAR(first.mu_sigma, 0.2, 1e-9);
  }
  auto est = make();
  std::vector<Estimate> out;
  size_t k = 0;
  for (; k < samples.size() && samples[k].t < 5.0; ++k) out.push_back(est->update(samples[k]));
  ASSERT_LT(k, samples.size());
  const double sigma_before = out.back().mu_sigma;
  est->inform(samples[k - 1].t, 0.3, 0.3);
  // The estimate right after the information (the last sample repeated: nothing to predict,
  // status missing) is the prior; an excited sample may move it at once.
  const Estimate next = est->update(samples[k - 1]);
  EXPECT_NEAR(next.mu_max, 0.3, 1e-9) << "the next estimate does not start from the prior";
  EXPECT_NEAR(next.mu_sigma, 0.3, 1e-9);
  EXPECT_GT(next.mu_sigma, sigma_before) << "sigma did not widen";
  for (; k < samples.size(); ++k) out.push_back(est->update(samples[k]));
  expectSane(samples, out);
  const double mu = sim.log.truth.back().mu_max;
  EXPECT_NEAR(out.back().mu_max, mu, c.band * mu) << "the measurements did not refine the prior";
  // Outside the bounds: clamped, never NaN.
  est->inform(samples.back().t, 10.0, 5.0);
  Sample after = samples.back();
  after.t += 1e-3;
  const Estimate clamped = est->update(after);
  EXPECT_LE(clamped.mu_max, c.mu_hi + 1e-12);
  EXPECT_TRUE(std::isfinite(clamped.mu_sigma));
  EXPECT_THROW(est->inform(kNaN, 0.5, 0.1), std::invalid_argument);
  EXPECT_THROW(est->inform(1.0, kInf, 0.1), std::invalid_argument);
  EXPECT_THROW(est->inform(1.0, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(est->inform(1.0, 0.5, kNaN), std::invalid_argument);
}

TEST_P(EstimatorConformance, BadOptionsNameTheKey) {
  std::vector<std::pair<std::string, std::string>> bad = GetParam().bad_options;
  bad.push_back({"no_such_option", "1"});
  for (const auto& [key, value] : bad) {
    try {
      GetParam().build(configWith(key, value));
      ADD_FAILURE() << "options." << key << " = " << value << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos)
          << "message does not name '" << key << "': " << e.what();
    }
  }
}

TEST_P(EstimatorConformance, OptionErrorsHaveFileLineAndFullKey) {
  // Both a range error and a cross-field error name the file, the line of the key and the
  // whole key path.
  if (GetParam().options_path != std::vector<std::string>{"options"}) {
    GTEST_SKIP() << "options not under `options:` (a wrapper's inner config, a two-timescale "
                    "estimator's `slow:`): BadOptionsNameTheKey covers them";
  }
  const std::string type = loadYamlFile(GetParam().config_file)["type"].as<std::string>();
  for (const auto& [yaml, key, line] :
       {std::tuple<std::string, std::string, int>{"  q_vx: -1\n", "options.q_vx", 4},
        {"  mu_lower: 0.5\n  mu_upper: 0.4\n", "options.mu_upper", 5}}) {
    const std::string text = "type: " + type + "\nmodel: {simplified_mf: {}}\noptions:\n" + yaml;
    try {
      GetParam().build(ConfigMap(YAML::Load(text), "cfg.yaml"));
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find("cfg.yaml:" + std::to_string(line) + ": key '" + key),
                std::string::npos)
          << e.what();
    }
  }
}

TEST_P(EstimatorConformance, SampleGapsAreReported) {
  // One sample per second: every update comes after a gap > max_gap and restarts.
  const SimulationResult sim = simulateSawtooth(0.8, 8.0, {{0.0, 1.0}}, 3);
  std::vector<Sample> samples;
  for (size_t k = 0; k < sim.log.samples.size(); k += 1000) samples.push_back(sim.log.samples[k]);
  ASSERT_GE(samples.size(), 7u);
  auto est = make();
  const std::vector<Estimate> out = run(*est, samples);
  expectSane(samples, out);
  for (size_t k = 1; k < out.size(); ++k) {
    EXPECT_NE(out[k].status, EstimateStatus::kOk) << "t = " << samples[k].t;
    EXPECT_NE(out[k].detail.find("gap"), std::string::npos) << out[k].detail;
  }
}

TEST_P(EstimatorConformance, MissingTorqueHoldsMuAndGrowsSigma) {
  const SimulationResult sim = simulateSawtooth(0.8, 4.0, {{0.0, 1.0}}, 4);
  std::vector<Sample> samples = sim.log.samples;
  for (Sample& s : samples) {
    if (s.t >= 1.0) s.T2 = kNaN;
  }
  auto est = make();
  const std::vector<Estimate> out = run(*est, samples);
  expectSane(samples, out);
  // 0.1 s after the torque vanished (well beyond max_gap = 0.05 s): held from there on.
  size_t first = 0;
  while (samples[first].t < 1.1) ++first;
  const double mu = out[first].mu_max;
  double sigma = out[first].mu_sigma;
  for (size_t k = first; k < out.size(); ++k) {
    ASSERT_EQ(out[k].status, EstimateStatus::kHold) << "t = " << samples[k].t;
    ASSERT_EQ(out[k].mu_max, mu) << "t = " << samples[k].t;
    ASSERT_GE(out[k].mu_sigma, sigma) << "t = " << samples[k].t;
    sigma = out[k].mu_sigma;
  }
  EXPECT_GT(out.back().mu_sigma, out[first].mu_sigma);
}

}  // namespace motomu::conformance
