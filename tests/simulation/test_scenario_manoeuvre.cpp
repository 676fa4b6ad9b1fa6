/// @file test_scenario_manoeuvre.cpp
/// Manoeuvres: the sawtooth meets the excitation e within 1 % on every complete, uncapped
/// segment (e = 0.5 and 0.8, across friction steps), capped segments sit at the wheelie/stoppie
/// margin, the speed stays in a band; braking ramps to e; the summary matches the log.
/// Sensors: same seed -> bit-identical log, other seed -> other noise, noise/bias statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "motomu/simulation/simulation.hpp"

namespace motomu {
namespace {

Scenario sawtooth(double e, double duration) {
  Scenario s = Scenario::defaults();
  s.duration = duration;
  s.setExcitation(e);
  s.friction = {{0.0, 1.0}, {8.0, 0.6}, {16.0, 0.4}};
  return s;
}

class SawtoothExcitation : public ::testing::TestWithParam<double> {};

TEST_P(SawtoothExcitation, MetWithinOnePercentOnEveryUncappedSegment) {
  const double e = GetParam();
  const Scenario s = sawtooth(e, 24.0);
  const SimulationResult r = simulate(s);
  ASSERT_FALSE(r.stopped_early);
  ASSERT_EQ(r.segments.size(), 12u);
  const double mg = s.bike.mass * s.bike.gravity;
  int uncapped = 0;
  for (const SegmentResult& g : r.segments) {
    ASSERT_TRUE(g.complete) << g.index;
    // Alternating: even segments drive the rear, odd ones brake the front.
    EXPECT_EQ(g.kind, g.index % 2 == 0 ? SegmentKind::kDrive : SegmentKind::kBrake);
    // Independent check from the log row at the end of the ramp: mu_i = F_xi / F_zi against
    // e * lambda * peakFriction(tyre at lambda = 1, F_zi).
    const std::size_t row = static_cast<std::size_t>(std::llround(g.t_end / s.plant.step));
    const TruthSample& t = r.log.truth.at(row);
    const bool drive = g.kind == SegmentKind::kDrive;
    const double mu = drive ? t.mu2 : t.mu1;
    const double fz = drive ? t.fz2 : t.fz1;
    const double peak = t.lambda_mux * peakFriction(drive ? s.rear_tyre : s.front_tyre, fz);
    EXPECT_NEAR(g.achieved_mu, mu, 1e-12);
    EXPECT_GT(drive ? mu : -mu, 0.0) << "drive pushes, brake pulls";
    const double limit =
        drive ? s.bike.cg_to_rear / s.bike.cg_height : s.bike.cgToFront() / s.bike.cg_height;
    if (g.capped) {
      EXPECT_GT(e * peak, 0.95 * limit);
      EXPECT_NEAR(std::abs(mu) / (0.95 * limit), 1.0, 0.01) << "segment " << g.index;
    } else {
      ++uncapped;
      EXPECT_NEAR(std::abs(mu) / peak / e, 1.0, 0.01) << "segment " << g.index;
      EXPECT_NEAR(g.excitation, std::abs(mu) / peak, 1e-9);
    }
    // The log-definition excitation (docs/architecture.md) is what the summary prints.
    EXPECT_NEAR(g.excitation_log, std::max(std::abs(t.mu1), std::abs(t.mu2)) / t.mu_max, 1e-12);
    EXPECT_GT(t.fz1, 0.02 * mg);
    EXPECT_GT(t.fz2, 0.02 * mg);
  }
  EXPECT_GE(uncapped, e < 0.6 ? 12 : 6);
  // Speed band: drag compensation keeps the bike between 12 and 35 m/s.
  EXPECT_GT(r.v_min, 12.0);
  EXPECT_LT(r.v_max, 35.0);
}

INSTANTIATE_TEST_SUITE_P(Excitations, SawtoothExcitation, ::testing::Values(0.5, 0.8));

TEST(Sawtooth, HighExcitationIsCappedBelowTheWheelieLimit) {
  const Scenario s = sawtooth(1.0, 8.0);
  const SimulationResult r = simulate(s);
  ASSERT_FALSE(r.stopped_early);
  int capped = 0;
  for (const SegmentResult& g : r.segments) {
    if (g.capped) ++capped;
    EXPECT_LE(std::abs(g.achieved_mu), 0.95 * g.limit_mu * 1.01);
  }
  EXPECT_GE(capped, 2);  // both limits are below mu_peak ~ 1.37 at lambda = 1
  EXPECT_TRUE(r.events.empty());
}

TEST(Sawtooth, FullExcitationAcrossAnUpStepRunsThroughWithReportedTransients) {
  // e = 1 targets the tyre's peak: overshooting shooting iterates end past the peak (the wheel
  // spins up or locks) and must be recognised. The up-step at 8 s comes when the front tyre
  // is at its wet peak slip: for a few ms the dry tyre's force lifts the rear wheel
  // (quasi-static loads); the run continues (lift_off: clamp) and reports it.
  Scenario s = Scenario::defaults();
  s.duration = 12.0;
  s.setExcitation(1.0);
  s.friction = {{0.0, 0.6}, {8.0, 1.0}};
  const SimulationResult r = simulate(s);
  EXPECT_FALSE(r.stopped_early);
  EXPECT_DOUBLE_EQ(r.t_end, 12.0);
  for (const SegmentResult& g : r.segments) {
    ASSERT_TRUE(g.complete);
    if (!g.capped) {
      EXPECT_NEAR(g.excitation, 1.0, 0.01) << "segment " << g.index;
    }
  }
  for (const SimulationEvent& e : r.events) {
    EXPECT_LT(e.t_end - e.t, 0.01) << toString(e.type) << " at " << e.t;
    EXPECT_NEAR(e.t, 8.0, 0.01);
  }
}

TEST(Sawtooth, DragCompensationHoldsTheSpeedOverALongRun) {
  Scenario s = sawtooth(0.8, 48.0);
  s.friction.clear();
  const SimulationResult with = simulate(s);
  s.manoeuvre.sawtooth.drag_compensation = false;
  const SimulationResult without = simulate(s);
  const double v_with = with.log.truth.back().vx, v_without = without.log.truth.back().vx;
  EXPECT_GT(v_with, 15.0);
  EXPECT_LT(v_with, 25.0);
  EXPECT_LT(v_without, v_with - 5.0);  // without it drag eats the speed
}

TEST(Braking, RampsToTheExcitationThenHolds) {
  Scenario s = Scenario::defaults();
  s.manoeuvre.type = ManoeuvreType::kBraking;
  s.manoeuvre.braking = {0.5, 1.5, 0.0};
  s.setExcitation(0.6);
  s.duration = 2.5;
  s.initial_speed = 25.0;
  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.segments.size(), 1u);
  const SegmentResult& g = r.segments[0];
  ASSERT_TRUE(g.complete);
  EXPECT_NEAR(g.excitation, 0.6, 0.006);
  EXPECT_NEAR(g.t_end, 1.999, 1e-9);
  // Held after the ramp.
  EXPECT_DOUBLE_EQ(r.log.samples.back().T1, r.log.samples[2100].T1);
  EXPECT_LT(r.log.samples.back().T1, 0.0);
  EXPECT_EQ(r.log.samples[400].T1, 0.0);
}

TEST(Sensors, SameSeedGivesABitIdenticalLog) {
  Scenario s = sawtooth(0.8, 4.0);
  s.sensors.torque_noise_front = 2.0;
  const SimulationResult a = simulate(s), b = simulate(s);
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  EXPECT_EQ(std::memcmp(a.log.samples.data(), b.log.samples.data(),
                        a.log.samples.size() * sizeof(Sample)),
            0);
  EXPECT_EQ(
      std::memcmp(a.log.truth.data(), b.log.truth.data(), a.log.truth.size() * sizeof(TruthSample)),
      0);
}

TEST(Sensors, OtherSeedGivesOtherNoiseOnTheSameTruth) {
  Scenario s = sawtooth(0.8, 2.0);
  const SimulationResult a = simulate(s);
  s.seed = 2;
  const SimulationResult b = simulate(s);
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.log.samples.size(); ++i) {
    ASSERT_EQ(a.log.truth[i].vx, b.log.truth[i].vx);
    if (a.log.samples[i].ax != b.log.samples[i].ax) ++differ;
    ASSERT_EQ(a.log.samples[i].T2, b.log.samples[i].T2);  // torque noise 0 by default
  }
  EXPECT_EQ(differ, static_cast<int>(a.log.samples.size()));
}

TEST(Sensors, NoiseAndBiasHaveTheConfiguredStatistics) {
  Scenario s = Scenario::defaults();
  s.manoeuvre.type = ManoeuvreType::kCoastDown;
  s.duration = 20.0;
  s.sensors.noise = {0.2, 0.1, 0.3};
  s.sensors.bias = {0.5, -0.2, 0.0};
  s.sensors.torque_noise_rear = 4.0;
  const SimulationResult noisy = simulate(s);
  s.sensors.noise = {0, 0, 0};
  s.sensors.bias = {0, 0, 0};
  s.sensors.torque_noise_rear = 0;
  const SimulationResult clean = simulate(s);
  const std::size_t n = noisy.log.samples.size();
  ASSERT_EQ(n, 20001u);
  double m[4] = {0, 0, 0, 0}, q[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Sample &a = noisy.log.samples[i], &c = clean.log.samples[i];
    const double d[4] = {a.ax - c.ax, a.omega1 - noisy.log.truth[i].omega1,
                         a.omega2 - noisy.log.truth[i].omega2, a.T2 - c.T2};
    for (int k = 0; k < 4; ++k) {
      m[k] += d[k];
      q[k] += d[k] * d[k];
    }
  }
  const double bias[4] = {0.5, -0.2, 0.0, 0.0}, sigma[4] = {0.2, 0.1, 0.3, 4.0};
  for (int k = 0; k < 4; ++k) {
    const double mean = m[k] / n, sd = std::sqrt(q[k] / n - mean * mean);
    EXPECT_NEAR(mean, bias[k], 4 * sigma[k] / std::sqrt(static_cast<double>(n))) << k;
    EXPECT_NEAR(sd / sigma[k], 1.0, 0.03) << k;
  }
}

TEST(Sensors, LowerRateDecimates) {
  Scenario s = sawtooth(0.8, 2.0);
  s.sensors.rate = 100.0;
  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.log.samples.size(), 201u);
  EXPECT_EQ(r.decimation, 10);
  EXPECT_NEAR(r.log.samples[1].t, 0.01, 1e-15);
  s.sensors.rate = 300.0;
  EXPECT_THROW(simulate(s), std::invalid_argument);
}

TEST(Sensors, GaussianNoiseIsStandardNormal) {
  GaussianNoise g(42);
  const int n = 200000;
  double m = 0, q = 0, k4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = g.next();
    m += z;
    q += z * z;
    k4 += z * z * z * z;
  }
  EXPECT_NEAR(m / n, 0.0, 0.01);
  EXPECT_NEAR(q / n, 1.0, 0.01);
  EXPECT_NEAR(k4 / n, 3.0, 0.05);  // Gaussian kurtosis
}

}  // namespace
}  // namespace motomu
