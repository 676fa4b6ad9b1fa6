/// @file test_production_errors.cpp
/// The production-bike knobs (docs/sensors.md): ABS tone-ring wheel speeds (quantisation,
/// frame timing, latency, minimum speed), accelerometer scale/pitch/vibration and the grade's
/// gravity, torque gains and lags, rolling-radius errors, the road grade in the plant; bad
/// values name file, line and key; every knob off is bit-identical to the plain model; cached
/// truth + resample() equals simulate() with every knob on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string repo(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}
std::string broken(const std::string& name) {
  return std::string(MOTOMU_TEST_DATA_DIR) + "/scenarios_broken/" + name;
}

/// A noise-free sensor set at 1 kHz (only the knob under test acts).
SensorOptions quiet() {
  SensorOptions o;
  o.noise = {0.0, 0.0, 0.0};
  return o;
}

ToneRingOptions ring(int teeth, double rate, double latency) {
  ToneRingOptions r;
  r.teeth = teeth;
  r.rate = rate;
  r.latency = latency;
  return r;
}

/// Feeds constant-speed wheels (omega on both) for `n` samples at 1 kHz; returns omega1.
std::vector<double> runRing(const SensorOptions& o, double omega, int n, std::uint64_t seed = 1) {
  SensorModel m(o, seed);
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(m.measure(k * 1e-3, 0, 0, 0, omega, omega).omega1);
  return out;
}

TEST(ToneRing, FramesAtTheCanRateCarryTheLatencyAndNaNBetween) {
  SensorOptions o = quiet();
  o.tone_ring_front = ring(48, 100.0, 0.02);
  const double omega = 60.0;
  const std::vector<double> w = runRing(o, omega, 500);
  for (int k = 0; k < 500; ++k) {
    // Frames are computed at k = 0, 10, 20, ... and appear 20 samples later; the first frame
    // (k = 0) has no edge yet.
    if (k % 10 == 0 && k >= 30) {
      ASSERT_TRUE(std::isfinite(w[k])) << k;
      // Exact edges, constant speed: the period measurement is exact (to rounding).
      EXPECT_NEAR(w[k], omega, 1e-9 * omega) << k;
    } else {
      EXPECT_TRUE(std::isnan(w[k])) << k << " " << w[k];
    }
  }
}

TEST(ToneRing, LatencyShiftsTheFramesBySamples) {
  SensorOptions a = quiet(), b = quiet();
  a.tone_ring_front = ring(48, 100.0, 0.0);
  b.tone_ring_front = ring(48, 100.0, 0.013);  // released at the first sample >= t + 13 ms
  a.tone_ring_front.pitch_error = b.tone_ring_front.pitch_error = 0.01;
  SensorModel ma(a, 4), mb(b, 4);
  std::vector<double> wa, wb;
  for (int k = 0; k < 1000; ++k) {
    const double omega = 40.0 + 20.0 * std::sin(k * 1e-3 * 3.0);
    wa.push_back(ma.measure(k * 1e-3, 0, 0, 0, omega, omega).omega1);
    wb.push_back(mb.measure(k * 1e-3, 0, 0, 0, omega, omega).omega1);
  }
  int frames = 0;
  for (int k = 0; k + 13 < 1000; ++k) {
    EXPECT_TRUE(same(wa[k], wb[k + 13])) << k;
    frames += std::isfinite(wa[k]) ? 1 : 0;
  }
  EXPECT_GE(frames, 95);
}

TEST(ToneRing, TimerResolutionQuantisesAndLowSpeedIsNoisier) {
  // Edge times floored to 50 us: the period error is at most 50 us over the measured window
  // (>= one tooth period at low speed, >= a frame minus a period at high speed).
  auto spread = [](double omega, double pitch_error, double resolution) {
    SensorOptions o = quiet();
    o.tone_ring_front = ring(48, 100.0, 0.0);
    o.tone_ring_front.pitch_error = pitch_error;
    o.tone_ring_front.timer_resolution = resolution;
    const std::vector<double> w = runRing(o, omega, 3000, 9);
    double worst = 0.0, sum2 = 0.0;
    int n = 0;
    for (double v : w) {
      if (!std::isfinite(v)) continue;
      worst = std::max(worst, std::abs(v / omega - 1.0));
      sum2 += (v / omega - 1.0) * (v / omega - 1.0);
      ++n;
    }
    EXPECT_GT(n, 250);
    return std::make_pair(worst, std::sqrt(sum2 / n));
  };
  const double period_slow = 2.0 * kPi / 48.0 / 20.0, period_fast = 2.0 * kPi / 48.0 / 200.0;
  const auto slow = spread(20.0, 0.0, 50e-6), fast = spread(200.0, 0.0, 50e-6);
  EXPECT_GT(slow.first, 1e-4);  // quantised: not exact
  EXPECT_GT(fast.first, 1e-4);
  EXPECT_LE(slow.first, 50e-6 / period_slow * 1.01);
  EXPECT_LE(fast.first, 50e-6 / (0.01 - period_fast) * 1.01);
  // Tooth pitch errors: relative error ~ sigma sqrt(2) / edges per frame, so few edges per
  // frame (low speed) are noisier.
  const auto slow_p = spread(20.0, 0.01, 0.0), fast_p = spread(200.0, 0.01, 0.0);
  EXPECT_GT(slow_p.second, 3.0 * fast_p.second);
  EXPECT_GT(fast_p.second, 1e-4);
}

TEST(ToneRing, NoValueBelowTheMinimumSpeedAndAtStandstill) {
  SensorOptions o = quiet();
  o.tone_ring_front = ring(48, 100.0, 0.0);
  o.tone_ring_front.min_speed = 3.0;
  int finite = 0;
  for (double v : runRing(o, 3.5, 1000)) finite += std::isfinite(v) ? 1 : 0;
  EXPECT_GE(finite, 85);  // 100 frames, the first few before two edges
  for (double v : runRing(o, 2.5, 1000)) EXPECT_TRUE(std::isnan(v));
  // Decelerating to standstill: the value decays while edges stop, then there is none.
  SensorModel m(o, 1);
  double last = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double omega = k < 1000 ? 30.0 : std::max(0.0, 30.0 - 0.03 * (k - 1000));
    const double w = m.measure(k * 1e-3, 0, 0, 0, omega, omega).omega1;
    if (k > 2500) {
      EXPECT_TRUE(std::isnan(w)) << k;
    }
    if (std::isfinite(w)) last = w;
  }
  EXPECT_GE(last, 3.0);
}

TEST(ToneRing, SignalResolutionRoundsTheValue) {
  SensorOptions o = quiet();
  o.tone_ring_front = ring(48, 100.0, 0.0);
  o.tone_ring_front.signal_resolution = 0.25;
  for (double v : runRing(o, 60.1, 500)) {
    if (std::isfinite(v)) {
      EXPECT_EQ(v, 60.0);
    }
  }
}

TEST(Accelerometer, ScalePitchAndGradeEnterAsDocumented) {
  SensorOptions o = quiet();
  o.accelerometer.scale_error = 0.03;
  o.accelerometer.mounting_pitch = 2.0 * kPi / 180.0;
  SensorEnvironment env;
  env.road = RoadProfile({{0.0, 5.0}});
  env.gravity = 9.81;
  SensorModel m(o, 1, env);
  const double theta = std::atan(0.05), phi = 2.0 * kPi / 180.0;
  const double ax = -3.0;
  const double expected = 1.03 * ((ax + 9.81 * std::sin(theta)) * std::cos(phi) +
                                  9.81 * std::cos(theta) * std::sin(phi));
  EXPECT_NEAR(m.measure(0.0, 0, 0, ax, 50, 50).ax, expected, 1e-12);
  // Grade alone: a_x = dv/dt + g sin(theta).
  SensorModel flat_mount(quiet(), 1, env);
  EXPECT_NEAR(flat_mount.measure(0.0, 0, 0, ax, 50, 50).ax, ax + 9.81 * std::sin(theta), 1e-12);
}

TEST(Accelerometer, VibrationAtTheEngineOrder) {
  SensorOptions o = quiet();
  o.accelerometer.engine_ratio = 5.0;
  o.accelerometer.orders = {{2.0, 0.4}};
  SensorModel m(o, 3);
  // omega_2 = 20 rad/s -> crank 100 rad/s -> second order 200 rad/s (31.8 Hz).
  const int n = 20000;
  double sum2 = 0.0, re = 0.0, im = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    const double a = m.measure(t, 0, 0, 0, 20.0, 20.0).ax;
    sum2 += a * a;
    re += a * std::cos(200.0 * t);
    im += a * std::sin(200.0 * t);
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.4 / std::sqrt(2.0), 0.01);
  EXPECT_NEAR(2.0 * std::hypot(re, im) / n, 0.4, 0.01);  // all of it at 2 x crank
}

TEST(TorqueError, GainAndFirstOrderLag) {
  SensorOptions o = quiet();
  o.torque_error.rear_gain = 0.9;
  o.torque_error.rear_lag = 0.05;
  o.torque_error.front_gain = 1.2;
  SensorModel m(o, 1);
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    const double applied = k == 0 ? 0.0 : 100.0;  // step at the second sample
    const Sample s = m.measure(t, -50.0, applied, 0, 50, 50);
    EXPECT_NEAR(s.T1, 1.2 * -50.0, 1e-12);  // no lag on T1
    if (k == 50) {
      EXPECT_NEAR(s.T2, 0.9 * 100.0 * (1.0 - std::exp(-0.050 / 0.05)), 1e-9);
    }
    if (k == 1000) {
      EXPECT_NEAR(s.T2, 90.0, 1e-6);
    }
  }
}

/// A short constant-speed run (free rolling) from the shipped defaults.
Scenario cruise() {
  Scenario s = Scenario::defaults();
  s.duration = 2.0;
  s.manoeuvre.type = ManoeuvreType::kConstantSpeed;
  s.manoeuvre.constant_speed.speed = 20.0;
  s.sensors = quiet();
  return s;
}

TEST(RadiusError, WheelsRollOnTheEffectiveRadius) {
  Scenario s = cruise();
  s.radius_error = {0.01, -0.02};
  const SimulationResult r = simulate(s);
  const TruthSample& last = r.log.truth.back();
  // The plant's slip uses the effective radius: omega_i r_i,nominal / v = (1 + kappa_i) /
  // (1 + e_i); the estimators' nominal radius sees an extra slip of about -e_i.
  EXPECT_NEAR(r.log.samples.back().omega1 * s.bike.radius_front / last.vx,
              (1.0 + last.kappa1) / 1.01, 1e-9);
  EXPECT_NEAR(r.log.samples.back().omega2 * s.bike.radius_rear / last.vx,
              (1.0 + last.kappa2) / 0.98, 1e-9);
  EXPECT_LT(std::abs(last.kappa1), 2e-3);
  EXPECT_NEAR(s.plantBike().radius_rear, 0.98 * s.bike.radius_rear, 1e-15);
}

TEST(RoadGrade, PlantFeelsGravityAlongTheRoadAndTheAccelerometerSeesIt) {
  const Scenario s = Scenario::defaults();
  const double theta = std::atan(0.06);
  Plant flat(s.bike, s.front_tyre, s.rear_tyre);
  Plant hill(s.bike, s.front_tyre, s.rear_tyre, {}, {}, RoadProfile({{0.0, 6.0}}));
  flat.reset(20.0);
  hill.reset(20.0);
  EXPECT_NEAR(hill.grade(), theta, 1e-15);
  const PlantEvaluation ef = flat.evaluate(0.0, 50.0), eh = hill.evaluate(0.0, 50.0);
  // Same slips: the difference is gravity along the road and f_r m g (1 - cos).
  const double m = s.bike.mass, g = s.bike.gravity;
  const double roll_change = s.bike.rolling_resistance * g * (1.0 - std::cos(theta));
  EXPECT_NEAR(eh.forces.ax - ef.forces.ax, -g * std::sin(theta) + roll_change, 5e-3);
  EXPECT_NEAR(eh.fz1 + eh.fz2, m * g * std::cos(theta), 1e-6 * m * g);
  // Simulated: uphill the bike slows more; a_x reads dv/dt + g sin(theta).
  Scenario up = cruise();
  up.manoeuvre.type = ManoeuvreType::kCoastDown;
  up.road = RoadProfile({{0.0, 6.0}});
  Scenario level = up;
  level.road = RoadProfile();
  const SimulationResult ru = simulate(up), rl = simulate(level);
  EXPECT_LT(ru.log.truth.back().vx, rl.log.truth.back().vx - 0.9 * g * std::sin(theta) * 1.9);
  const SimulationResult exact = simulateTruth(up);
  for (std::size_t i = 0; i < exact.log.samples.size(); i += 250) {
    EXPECT_NEAR(ru.log.samples[i].ax, exact.log.samples[i].ax + g * std::sin(theta), 1e-12);
  }
  // Linear between the profile's points, constant outside.
  const RoadProfile p({{10.0, 0.0}, {20.0, 4.0}});
  EXPECT_EQ(p.percentAt(0.0), 0.0);
  EXPECT_NEAR(p.percentAt(15.0), 2.0, 1e-12);
  EXPECT_EQ(p.percentAt(99.0), 4.0);
}

/// Every knob explicitly at its "off" value: bit-identical to the file without them.
TEST(ProductionKnobs, OffIsBitIdentical) {
  Scenario plain = Scenario::fromYamlFile(repo("benchmarks/scenarios/paper_sawtooth.yaml"));
  YAML::Node off = YAML::Load(
      "sensors:\n"
      "  wheel_speed: {teeth: 0, rate: 50, latency: 0.02}\n"
      "  accelerometer: {scale_error: 0, mounting_pitch_deg: 0, engine_ratio: 0}\n"
      "  torque_error: {T1_gain: 1, T2_gain: 1, T1_lag: 0, T2_lag: 0}\n"
      "radius_error: {front: 0, rear: 0}\n"
      "road: {grade: [{t: 0, percent: 0}, {t: 10, percent: 0}]}\n");
  Scenario knobs = Scenario::fromYamlFile(repo("benchmarks/scenarios/paper_sawtooth.yaml"), off);
  plain.duration = knobs.duration = 14.0;
  EXPECT_EQ(truthKey(plain), truthKey(knobs));
  EXPECT_EQ(formatSummary(knobs, SimulationResult{}).find("errors"), std::string::npos);
  const SimulationResult a = simulate(plain), b = simulate(knobs);
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  for (std::size_t i = 0; i < a.log.samples.size(); ++i) {
    const Sample &x = a.log.samples[i], &y = b.log.samples[i];
    ASSERT_TRUE(same(x.ax, y.ax) && same(x.omega1, y.omega1) && same(x.omega2, y.omega2) &&
                same(x.T1, y.T1) && same(x.T2, y.T2))
        << i;
    ASSERT_TRUE(same(a.log.truth[i].vx, b.log.truth[i].vx)) << i;
  }
}

/// production_sawtooth (every knob on), cut short: the harness path (one truth, resample per
/// seed) equals simulate() bit for bit, and the seeds differ in every error's random part.
TEST(ProductionKnobs, ResampleEqualsSimulateWithEveryKnobOn) {
  Scenario s = Scenario::fromYamlFile(repo("benchmarks/scenarios/production_sawtooth.yaml"));
  s.duration = 8.0;
  ASSERT_TRUE(s.sensors.tone_ring_front.enabled() && s.sensors.accelerometer.hasErrors() &&
              s.sensors.torque_error.hasErrors() && s.radius_error.any() && !s.road.flat());
  ASSERT_TRUE(resamplingIsExact(s));
  const SimulationResult truth = simulateTruth(s);
  // The summary of `motomu simulate` shows every error that is set.
  const std::string summary = formatSummary(s, truth);
  for (const char* part :
       {"errors     front tone ring 48 teeth at 100 Hz, +10 ms",
        "a_x scale +2 %, pitch 1 deg, 2 engine orders", "T1 x1.15 lag 0 ms, T2 x0.95 lag 30 ms",
        "radius +0.5 % / -1 %", "grade -4 .. 4 %"}) {
    EXPECT_NE(summary.find(part), std::string::npos) << part << "\n" << summary;
  }
  std::vector<SimulationResult> logs;
  for (std::uint64_t seed : {1u, 2u}) {
    s.seed = seed;
    const SimulationResult full = simulate(s);
    const SimulationResult re = resample(s, truth, seed);
    ASSERT_EQ(full.log.samples.size(), re.log.samples.size());
    for (std::size_t i = 0; i < full.log.samples.size(); ++i) {
      const Sample &x = full.log.samples[i], &y = re.log.samples[i];
      ASSERT_TRUE(same(x.ax, y.ax) && same(x.omega1, y.omega1) && same(x.omega2, y.omega2) &&
                  same(x.T1, y.T1) && same(x.T2, y.T2))
          << "seed " << seed << " sample " << i;
    }
    logs.push_back(full);
  }
  int differ = 0, frames = 0;
  for (std::size_t i = 0; i < logs[0].log.samples.size(); ++i) {
    const double a = logs[0].log.samples[i].omega2, b = logs[1].log.samples[i].omega2;
    if (std::isfinite(a)) ++frames;
    if (std::isfinite(a) && std::isfinite(b) && a != b) ++differ;
  }
  EXPECT_GT(frames, 700);         // 100 Hz for 8 s
  EXPECT_GT(differ, frames / 4);  // other ring phase and pitch errors
  // Radius errors and the road shape the trajectory: they are part of the truth key.
  Scenario other = s;
  other.radius_error.rear = -0.011;
  EXPECT_NE(truthKey(other), truthKey(s));
  EXPECT_THROW(resample(other, truth, 1), std::invalid_argument);
  other = s;
  other.road = RoadProfile({{0.0, 1.0}});
  EXPECT_THROW(resample(other, truth, 1), std::invalid_argument);
  // Sensor errors do not: another tone ring reuses the truth.
  other = s;
  other.sensors.tone_ring_rear.teeth = 60;
  EXPECT_NO_THROW(resample(other, truth, 1));
}

struct BrokenKnob {
  const char* file;
  const char* location;
  const char* key;
  const char* text;
};

class BrokenProductionKnob : public ::testing::TestWithParam<BrokenKnob> {};

TEST_P(BrokenProductionKnob, MessageNamesFileLineAndKeyAndCliExitsTwo) {
  const BrokenKnob& c = GetParam();
  std::string msg = "no error";
  try {
    Scenario::fromYamlFile(broken(c.file));
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find(c.location), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.text), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BrokenProductionKnob,
    ::testing::Values(BrokenKnob{"tone_ring_teeth.yaml", "tone_ring_teeth.yaml:4",
                                 "sensors.wheel_speed.teeth", "teeth"},
                      BrokenKnob{"tone_ring_rate.yaml", "tone_ring_rate.yaml:6",
                                 "sensors.wheel_speed.rear.rate", "must divide the sensor rate"},
                      BrokenKnob{"tone_ring_with_noise.yaml", "tone_ring_with_noise.yaml:3",
                                 "sensors.noise.omega1", "tone-ring"},
                      BrokenKnob{"tone_ring_unknown_key.yaml", "tone_ring_unknown_key.yaml:4",
                                 "sensors.wheel_speed.latnecy", "unknown key"},
                      BrokenKnob{"vibration_no_ratio.yaml", "vibration_no_ratio.yaml:4",
                                 "sensors.accelerometer.orders", "engine_ratio"},
                      BrokenKnob{"mounting_pitch.yaml", "mounting_pitch.yaml:3",
                                 "sensors.accelerometer.mounting_pitch_deg", "out of range"},
                      BrokenKnob{"torque_gain_zero.yaml", "torque_gain_zero.yaml:3",
                                 "sensors.torque_error.T2_gain", "out of range"},
                      BrokenKnob{"torque_lag_negative.yaml", "torque_lag_negative.yaml:3",
                                 "sensors.torque_error.T1_lag", "out of range"},
                      BrokenKnob{"radius_error_large.yaml", "radius_error_large.yaml:2",
                                 "radius_error.rear", "out of range"},
                      BrokenKnob{"grade_order.yaml", "grade_order.yaml:6", "road.grade[2].t",
                                 "increasing"},
                      BrokenKnob{"grade_steep.yaml", "grade_steep.yaml:4", "road.grade[0].percent",
                                 "out of range"},
                      BrokenKnob{"road_unknown_key.yaml", "road_unknown_key.yaml:2", "road.slope",
                                 "unknown key"}));

TEST(ProductionKnobs, CliExitsTwoOnABadKnob) {
  const test_support::CliResult r =
      test_support::runCli("simulate '" + broken("tone_ring_rate.yaml") + "' --out /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tone_ring_rate.yaml:6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key 'sensors.wheel_speed.rear.rate'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace motomu
