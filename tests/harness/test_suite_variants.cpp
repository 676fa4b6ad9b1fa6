/// @file test_suite_variants.cpp
/// Scenario variants in a suite (`scenarios: [{file, name, set}]`): the overrides reach the
/// scenario the runner simulates, plain entries stay plain, bad overrides and duplicate names
/// fail at the suite entry; the shipped production suite loads.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/harness/suite.hpp"
#include "motomu/simulation/scenario.hpp"

namespace motomu::harness {
namespace {

std::string repo(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}

std::string writeSuite(const std::string& name, const std::string& scenarios) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << "name: variants\n"
                         "scenarios:\n"
                      << scenarios << "estimators: [ekf]\n";
  return path;
}

TEST(SuiteVariants, OverridesAreMergedIntoTheScenarioFile) {
  const std::string paper = repo("benchmarks/scenarios/paper_sawtooth.yaml");
  const std::string path =
      writeSuite("variants_ok.yaml", "  - " + paper +
                                         "\n"
                                         "  - file: " +
                                         paper +
                                         "\n"
                                         "    name: hill\n"
                                         "    set:\n"
                                         "      road: {grade: [{t: 0, percent: 3}]}\n"
                                         "      sensors: {torque_error: {T1_gain: 1.1}}\n");
  const Suite s = Suite::fromFile(path);
  ASSERT_EQ(s.scenarios.size(), 2u);
  ASSERT_EQ(s.scenario_overrides.size(), 2u);
  EXPECT_TRUE(s.scenario_overrides[0].IsNull());
  const Scenario plain = Scenario::fromYamlFile(s.scenarios[0], s.scenario_overrides[0]);
  const Scenario hill = Scenario::fromYamlFile(s.scenarios[1], s.scenario_overrides[1]);
  EXPECT_EQ(plain.name, "paper_sawtooth");
  EXPECT_TRUE(plain.road.flat());
  EXPECT_EQ(hill.name, "hill");
  EXPECT_DOUBLE_EQ(hill.road.percentAt(50.0), 3.0);
  EXPECT_DOUBLE_EQ(hill.sensors.torque_error.front_gain, 1.1);
  // Everything not overridden is the file's (deep merge keeps the other sensor keys).
  EXPECT_DOUBLE_EQ(hill.sensors.noise.ax, plain.sensors.noise.ax);
  EXPECT_EQ(hill.friction.size(), plain.friction.size());
}

TEST(SuiteVariants, BadOverridesAndDuplicateNamesFailAtTheSuiteEntry) {
  const std::string paper = repo("benchmarks/scenarios/paper_sawtooth.yaml");
  const std::string bad = writeSuite("variants_bad.yaml", "  - file: " + paper +
                                                              "\n"
                                                              "    name: steep\n"
                                                              "    set: {road: {grade: [{t: 0, "
                                                              "percent: 50}]}}\n");
  try {
    Suite::fromFile(bad);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "scenarios[0]");
    EXPECT_NE(std::string(e.what()).find("road.grade[0].percent"), std::string::npos) << e.what();
  }
  const std::string dup = writeSuite("variants_dup.yaml", "  - {file: " + paper +
                                                              ", name: a}\n"
                                                              "  - {file: " +
                                                              paper + ", name: a}\n");
  try {
    Suite::fromFile(dup);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scenarios[1]");
    EXPECT_NE(std::string(e.what()).find("duplicate scenario variant name 'a'"), std::string::npos)
        << e.what();
  }
  const std::string typo =
      writeSuite("variants_typo.yaml", "  - {file: " + paper + ", name: a, sett: {}}\n");
  try {
    Suite::fromFile(typo);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scenarios[0].sett");
  }
  // Overrides need a name; {file, role} alone is the plain file.
  const std::string noname =
      writeSuite("variants_noname.yaml", "  - {file: " + paper + ", set: {duration: 20.0}}\n");
  EXPECT_THROW(Suite::fromFile(noname), InputError);
  const std::string plain =
      writeSuite("variants_plain.yaml", "  - {file: " + paper + ", role: test}\n");
  const Suite p = Suite::fromFile(plain);
  EXPECT_TRUE(p.scenario_overrides.front().IsNull());
  EXPECT_EQ(p.scenario_roles.front(), ScenarioRole::kTest);
}

TEST(SuiteVariants, ShippedProductionSuiteLoads) {
  const Suite s = Suite::fromFile(repo("benchmarks/suites/production.yaml"));
  ASSERT_EQ(s.scenarios.size(), 20u);
  EXPECT_TRUE(s.scenario_overrides.front().IsNull());  // the error-free paper sawtooth
  EXPECT_TRUE(s.scenario_overrides.back().IsNull());   // production_sawtooth, all errors
  const Scenario ws = Scenario::fromYamlFile(s.scenarios[2], s.scenario_overrides[2]);
  EXPECT_EQ(ws.name, "wheel_speed_typical");
  EXPECT_EQ(ws.sensors.tone_ring_front.teeth, 48);
  EXPECT_EQ(ws.sensors.tone_ring_rear.teeth, 48);
  EXPECT_DOUBLE_EQ(ws.sensors.noise.ax, 0.05);  // the file's, not overridden
}

}  // namespace
}  // namespace motomu::harness
