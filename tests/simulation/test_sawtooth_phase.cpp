/// @file test_sawtooth_phase.cpp
/// The sawtooth's start delay and ramp friction (manoeuvre.hpp): the ramps start after the
/// lead-in and the friction schedule stays where it is; a ramp across an upward step aims at
/// the lowest friction it meets (never more than e of the low grip before the step); no delay
/// and steps on segment boundaries give the default run bit for bit; the YAML keys are strict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "motomu/core/error.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/tyre/tyre.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

Scenario sawtooth(double e, double duration) {
  Scenario s = Scenario::defaults();
  s.duration = duration;
  s.setExcitation(e);
  s.friction = {{0.0, 1.0}, {8.0, 0.6}};
  return s;
}

TEST(SawtoothPhase, RampsStartAfterTheLeadInAndTheScheduleStays) {
  Scenario s = sawtooth(0.8, 12.0);
  s.manoeuvre.sawtooth.start_delay = 1.234;
  const SimulationResult r = simulate(s);
  ASSERT_FALSE(r.stopped_early);
  ASSERT_GE(r.segments.size(), 5u);
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const SegmentResult& g = r.segments[i];
    EXPECT_NEAR(g.t_start, 1.234 + 2.0 * static_cast<double>(i), 1e-9) << i;
    EXPECT_EQ(g.kind, i % 2 == 0 ? SegmentKind::kDrive : SegmentKind::kBrake);
    if (g.complete && !g.capped) {
      EXPECT_NEAR(g.excitation, 0.8, 0.01) << i;
    }
  }
  // The lead-in holds the speed without braking; the friction step is where the scenario says.
  for (std::size_t k = 0; k < r.log.samples.size(); ++k) {
    const double t = r.log.samples[k].t;
    if (t < 1.233) {
      EXPECT_EQ(r.log.samples[k].T1, 0.0) << t;
      EXPECT_GE(r.log.samples[k].T2, 0.0) << t;
      EXPECT_NEAR(r.log.truth[k].vx, 20.0, 0.1) << t;
    }
    EXPECT_DOUBLE_EQ(r.log.truth[k].lambda_mux, t < 8.0 - 1e-9 ? 1.0 : 0.6) << t;
  }
}

TEST(SawtoothPhase, ARampAcrossAnUpwardStepAimsAtTheLowerFriction) {
  // The brake ramp [5, 7) s crosses the step 0.4 -> 1.0 at 6.0 s. Aiming at the end's friction
  // asks the wet tyre for 0.8 x 1.0 / 0.4 = 2 times e before the step; aiming at the lowest
  // friction never for more than e.
  Scenario s = Scenario::defaults();
  s.duration = 8.0;
  s.setExcitation(0.8);
  s.friction = {{0.0, 0.4}, {6.0, 1.0}};
  s.manoeuvre.sawtooth.start_delay = 3.0;  // drive ramp [3, 5) s, brake ramp [5, 7) s
  auto utilisationBeforeStep = [&](const SimulationResult& r) {
    double worst = 0.0;
    for (std::size_t k = 0; k < r.log.samples.size(); ++k) {
      const TruthSample& t = r.log.truth[k];
      if (r.log.samples[k].t < 5.0 || r.log.samples[k].t >= 6.0 - 1e-9) continue;
      worst = std::max(worst, std::abs(t.mu1) / (t.lambda_mux * peakFriction(s.front_tyre, t.fz1)));
    }
    return worst;
  };
  const SimulationResult end = simulate(s);
  s.manoeuvre.sawtooth.ramp_friction = RampFriction::kLowest;
  const SimulationResult lowest = simulate(s);
  ASSERT_GE(lowest.segments.size(), 2u);
  const SegmentResult& g = lowest.segments[1];
  ASSERT_EQ(g.kind, SegmentKind::kBrake);
  EXPECT_NEAR(g.friction_ratio, 0.4, 1e-12);
  EXPECT_NEAR(g.excitation, 0.8 * 0.4, 0.01);  // against the dry tyre at the ramp's end
  EXPECT_DOUBLE_EQ(end.segments[1].friction_ratio, 1.0);
  EXPECT_LE(utilisationBeforeStep(lowest), 0.8 * 1.01);
  EXPECT_GT(utilisationBeforeStep(end), 0.95);
  // A ramp that does not cross a step is the same in both runs.
  EXPECT_DOUBLE_EQ(lowest.segments[0].peak_torque, end.segments[0].peak_torque);
  EXPECT_LT(g.peak_torque, 0.6 * end.segments[1].peak_torque);
}

TEST(SawtoothPhase, NoDelayAndStepsOnSegmentBoundariesAreTheDefaultRunBitForBit) {
  Scenario s = sawtooth(0.8, 12.0);
  const SimulationResult a = simulate(s);
  s.manoeuvre.sawtooth.start_delay = 0.0;
  s.manoeuvre.sawtooth.ramp_friction = RampFriction::kLowest;
  const SimulationResult b = simulate(s);
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  EXPECT_EQ(std::memcmp(a.log.samples.data(), b.log.samples.data(),
                        a.log.samples.size() * sizeof(Sample)),
            0);
  EXPECT_EQ(
      std::memcmp(a.log.truth.data(), b.log.truth.data(), a.log.truth.size() * sizeof(TruthSample)),
      0);
  // A delay is part of the truth cache key, the ramp rule too.
  Scenario c = s;
  c.manoeuvre.sawtooth.start_delay = 0.5;
  EXPECT_NE(truthKey(s), truthKey(c));
  Scenario d = sawtooth(0.8, 12.0);
  EXPECT_NE(truthKey(s), truthKey(d));
}

std::string writeScenario(const std::string& name, const std::string& manoeuvre) {
  return test_support::writeTempFile(name + ".yaml", "duration: 4.0\nmanoeuvre:\n" + manoeuvre)
      .string();
}

TEST(SawtoothPhase, YamlKeysAreStrict) {
  const Scenario ok = Scenario::fromYamlFile(
      writeScenario("ok", "  type: sawtooth\n  start_delay: 1.5\n  ramp_friction: lowest\n"));
  EXPECT_DOUBLE_EQ(ok.manoeuvre.sawtooth.start_delay, 1.5);
  EXPECT_EQ(ok.manoeuvre.sawtooth.ramp_friction, RampFriction::kLowest);
  const Scenario plain = Scenario::fromYamlFile(writeScenario("plain", "  type: sawtooth\n"));
  EXPECT_DOUBLE_EQ(plain.manoeuvre.sawtooth.start_delay, 0.0);
  EXPECT_EQ(plain.manoeuvre.sawtooth.ramp_friction, RampFriction::kEnd);
  for (const auto& [name, text, key] :
       {std::tuple{"neg", "  type: sawtooth\n  start_delay: -1\n", "start_delay"},
        std::tuple{"bad", "  type: sawtooth\n  ramp_friction: middle\n", "ramp_friction"},
        std::tuple{"brake", "  type: braking\n  start_delay: 1\n", "start_delay"}}) {
    try {
      Scenario::fromYamlFile(writeScenario(name, text));
      ADD_FAILURE() << name << " accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("manoeuvre.") + key), std::string::npos) << what;
      EXPECT_NE(what.find(":4"), std::string::npos) << "line of the key: " << what;
    }
  }
}

}  // namespace
}  // namespace motomu
