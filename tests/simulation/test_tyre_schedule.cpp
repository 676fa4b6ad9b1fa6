/// @file test_tyre_schedule.cpp
/// Time-varying plant tyre scaling (tyre_schedule): interpolation, the plant applying it, the
/// scenario reader and its errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/simulation/plant.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {
namespace {

std::string repo(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}

TEST(TyreSchedule, LinearBetweenPointsHeldOutside) {
  const TyreScalingSchedule s(
      {{0.0, "both", "LKX", 0.8}, {60.0, "both", "lkx", 1.0}, {10.0, "front", "LCX", 1.1}});
  EXPECT_DOUBLE_EQ(s.at(0.0, "rear", "LKX"), 0.8);
  EXPECT_NEAR(s.at(30.0, "front", "LKX"), 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(s.at(90.0, "rear", "LKX"), 1.0);
  EXPECT_DOUBLE_EQ(s.at(0.0, "front", "LCX"), 1.1);
  EXPECT_TRUE(std::isnan(s.at(5.0, "rear", "LCX")));
  EXPECT_THROW(TyreScalingSchedule({{0.0, "both", "LMUX", 0.5}}), std::invalid_argument);
  EXPECT_THROW(TyreScalingSchedule({{0.0, "middle", "LKX", 0.5}}), std::invalid_argument);
  EXPECT_THROW(TyreScalingSchedule({{0.0, "both", "LKX", 11.0}}), std::invalid_argument);
  EXPECT_THROW(TyreScalingSchedule({{5.0, "both", "LKX", 0.9}, {5.0, "rear", "LKX", 1.0}}),
               std::invalid_argument);
}

TEST(TyreSchedule, WarmUpScenarioStiffensThePlantTyres) {
  Scenario sc = Scenario::fromYamlFile(repo("benchmarks/scenarios/tyre_mismatch/lkx_warmup.yaml"));
  ASSERT_EQ(sc.tyre_schedule.size(), 2u);
  sc.duration = 1.0;
  const SimulationResult cold = simulate(sc);
  Scenario warm = sc;
  warm.tyre_schedule.clear();
  warm.setTyreScaling("both", "LKX", 0.8);
  const SimulationResult constant = simulate(warm);
  // Over the first second the schedule is within 0.0033 of 0.8: nearly the constant 0.8 run,
  // but not the matched tyres (the slip of a driven wheel differs by ~20 %).
  Scenario matched = sc;
  matched.tyre_schedule.clear();
  const SimulationResult m = simulate(matched);
  const std::size_t i = cold.log.truth.size() - 1;
  const double k_cold = cold.log.truth[i].kappa2, k_const = constant.log.truth[i].kappa2,
               k_match = m.log.truth[i].kappa2;
  ASSERT_GT(std::abs(k_match), 1e-4);
  EXPECT_NEAR(k_cold / k_const, 1.0, 0.01);
  EXPECT_GT(std::abs(k_cold / k_match - 1.0), 0.1);
}

TEST(TyreSchedule, ReaderNamesTheEntry) {
  const std::string base = repo("benchmarks/scenarios/paper_sawtooth.yaml");
  const auto bad = [&](const char* yaml) {
    try {
      Scenario::fromYamlFile(base, YAML::Load(yaml));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(bad("tyre_schedule: [{t: 0}]").find("tyre_schedule[0]"), std::string::npos);
  EXPECT_NE(bad("tyre_schedule: [{t: 0, LMUX: 0.5}]").find("tyre_schedule[0]"), std::string::npos);
  EXPECT_NE(bad("tyre_schedule: [{t: 0, tyre: left, LKX: 0.5}]").find("tyre"), std::string::npos);
  EXPECT_NE(bad("tyre_schedule: [{t: 5, LKX: 0.9}, {t: 1, LKX: 1.0}]").find("increasing"),
            std::string::npos);
}

}  // namespace
}  // namespace motomu
