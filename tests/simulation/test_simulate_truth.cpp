/// @file test_simulate_truth.cpp
/// simulateTruth() + resample(): the sensor log of any seed from one noise-free simulation,
/// bit-identical to a full simulate() with that seed (so the harness can switch without
/// changing a result), and the cases where resample() must refuse.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "motomu/simulation/simulation.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

/// Bitwise equality (NaN == NaN, -0 != +0), as the CSV would show it.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectBitIdentical(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  ASSERT_EQ(a.log.truth.size(), b.log.truth.size());
  for (std::size_t i = 0; i < a.log.samples.size(); ++i) {
    const Sample &x = a.log.samples[i], &y = b.log.samples[i];
    ASSERT_TRUE(same(x.t, y.t) && same(x.T1, y.T1) && same(x.T2, y.T2) && same(x.ax, y.ax) &&
                same(x.omega1, y.omega1) && same(x.omega2, y.omega2))
        << "sample " << i;
    const TruthSample &p = a.log.truth[i], &q = b.log.truth[i];
    ASSERT_TRUE(same(p.vx, q.vx) && same(p.omega1, q.omega1) && same(p.omega2, q.omega2) &&
                same(p.mu_max, q.mu_max) && same(p.lambda_mux, q.lambda_mux) &&
                same(p.kappa1, q.kappa1) && same(p.kappa2, q.kappa2) && same(p.fx1, q.fx1) &&
                same(p.fx2, q.fx2) && same(p.fz1, q.fz1) && same(p.fz2, q.fz2) &&
                same(p.mu1, q.mu1) && same(p.mu2, q.mu2))
        << "truth " << i;
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].type, b.events[i].type);
    EXPECT_TRUE(same(a.events[i].t, b.events[i].t) && same(a.events[i].t_end, b.events[i].t_end));
  }
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_TRUE(same(a.segments[i].excitation, b.segments[i].excitation));
    EXPECT_TRUE(same(a.segments[i].excitation_log, b.segments[i].excitation_log));
    EXPECT_TRUE(same(a.segments[i].peak_torque, b.segments[i].peak_torque));
  }
  ASSERT_EQ(a.friction_steps.size(), b.friction_steps.size());
  EXPECT_EQ(a.stopped_early, b.stopped_early);
  EXPECT_TRUE(same(a.t_end, b.t_end) && same(a.v_min, b.v_min) && same(a.v_max, b.v_max));
  EXPECT_TRUE(same(a.mu_reference, b.mu_reference));
  EXPECT_EQ(a.plant_steps, b.plant_steps);
  EXPECT_EQ(a.substeps, b.substeps);
  EXPECT_EQ(a.decimation, b.decimation);
}

std::string paperScenario() {
  return std::string(MOTOMU_DATA_DIR) + "/benchmarks/scenarios/paper_sawtooth.yaml";
}

/// The paper sawtooth, 24 s (two friction levels incl. the 0.6 step), with bias and a lower
/// sensor rate so that every part of the sensor model is exercised.
Scenario shortPaper() {
  Scenario s = Scenario::fromYamlFile(paperScenario());
  s.duration = 24.0;
  s.sensors.bias = {0.02, -0.01, 0.03};
  s.sensors.rate = 500.0;
  return s;
}

TEST(SimulateTruth, ResampleIsBitIdenticalToSimulateForEverySeed) {
  Scenario s = shortPaper();
  const SimulationResult truth = simulateTruth(s);
  EXPECT_TRUE(truth.noise_free);
  for (std::uint64_t seed : {1u, 7u, 123456u}) {
    s.seed = seed;
    const SimulationResult full = simulate(s);
    EXPECT_FALSE(full.noise_free);
    expectBitIdentical(resample(s, truth, seed), full);
    // applySensors on the samples alone gives the same readings.
    const std::vector<Sample> samples = applySensors(s.sensors, truth.log.samples, seed);
    ASSERT_EQ(samples.size(), full.log.samples.size());
    EXPECT_EQ(std::memcmp(samples.data(), full.log.samples.data(), samples.size() * sizeof(Sample)),
              0);
  }
}

TEST(SimulateTruth, TruthSamplesAreTheExactSignals) {
  Scenario s = shortPaper();
  s.duration = 4.0;
  const SimulationResult truth = simulateTruth(s);
  // Noise-free and bias-free simulate() gives the same samples up to the +0.0 the sensor adds.
  s.sensors.noise = {0.0, 0.0, 0.0};
  s.sensors.bias = {0.0, 0.0, 0.0};
  const SimulationResult quiet = simulate(s);
  ASSERT_EQ(truth.log.samples.size(), quiet.log.samples.size());
  for (std::size_t i = 0; i < truth.log.samples.size(); ++i) {
    EXPECT_EQ(truth.log.samples[i].ax, quiet.log.samples[i].ax);
    EXPECT_EQ(truth.log.samples[i].omega1, truth.log.truth[i].omega1);
    EXPECT_EQ(truth.log.samples[i].omega2, truth.log.truth[i].omega2);
  }
  // The seed and the noise levels do not change the truth run.
  Scenario other = s;
  other.seed = 99;
  other.sensors.noise = {1.0, 2.0, 3.0};
  other.sensors.bias = {0.5, 0.5, 0.5};
  expectBitIdentical(simulateTruth(other), truth);
}

TEST(SimulateTruth, OpenLoopManoeuvreWithTorqueNoiseResamplesExactly) {
  const std::string path =
      test_support::writeTempFile("torque.csv", "t,T1,T2\n0,0,0\n1,0,150\n2,-200,0\n3,-200,0\n")
          .string();
  Scenario s = Scenario::defaults();
  s.duration = 3.0;
  s.manoeuvre.type = ManoeuvreType::kTorqueCsv;
  s.manoeuvre.torque_file = path;
  s.manoeuvre.torque_table = TorqueTable::fromCsvFile(path);
  s.sensors.torque_noise_front = 2.0;
  s.sensors.torque_noise_rear = 3.0;
  ASSERT_TRUE(s.manoeuvre.isOpenLoop());
  ASSERT_TRUE(resamplingIsExact(s));
  const SimulationResult truth = simulateTruth(s);
  s.seed = 5;
  expectBitIdentical(resample(s, truth, 5), simulate(s));
  std::filesystem::remove(path);
}

TEST(SimulateTruth, RefusesTorqueNoiseWithAClosedLoopManoeuvre) {
  Scenario s = Scenario::defaults();
  s.duration = 0.5;
  const SimulationResult truth = simulateTruth(s);
  s.sensors.torque_noise_rear = 1.0;
  EXPECT_FALSE(s.manoeuvre.isOpenLoop());  // the sawtooth shoots on the true state
  EXPECT_FALSE(resamplingIsExact(s));
  try {
    resample(s, truth, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("torque noise"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sawtooth"), std::string::npos) << e.what();
  }
  // braking to an excitation and constant_speed are closed-loop too; a fixed brake torque is not.
  s.manoeuvre.type = ManoeuvreType::kConstantSpeed;
  EXPECT_FALSE(s.manoeuvre.isOpenLoop());
  s.manoeuvre.type = ManoeuvreType::kBraking;
  s.manoeuvre.braking.torque = 0.0;
  EXPECT_FALSE(s.manoeuvre.isOpenLoop());
  s.manoeuvre.braking.torque = 300.0;
  EXPECT_TRUE(s.manoeuvre.isOpenLoop());
  s.manoeuvre.type = ManoeuvreType::kCoastDown;
  EXPECT_TRUE(s.manoeuvre.isOpenLoop());
}

TEST(SimulateTruth, RefusesANoisyResultOrAnotherScenariosTruth) {
  Scenario s = Scenario::defaults();
  s.duration = 0.5;
  const SimulationResult noisy = simulate(s);
  EXPECT_THROW(resample(s, noisy, 1), std::invalid_argument);
  const SimulationResult truth = simulateTruth(s);
  Scenario other = s;
  other.setExcitation(0.5);
  EXPECT_THROW(resample(other, truth, 1), std::invalid_argument);
  other = s;
  other.sensors.rate = 500.0;
  EXPECT_THROW(resample(other, truth, 1), std::invalid_argument);
  other = s;
  other.friction = {{0.25, 0.6}};
  EXPECT_THROW(resample(other, truth, 1), std::invalid_argument);
  // Noise and bias may differ: they only enter the sensor model.
  other = s;
  other.sensors.noise = {0.2, 0.1, 0.1};
  other.sensors.bias = {0.1, 0.0, 0.0};
  EXPECT_NO_THROW(resample(other, truth, 1));
}

}  // namespace
}  // namespace motomu
