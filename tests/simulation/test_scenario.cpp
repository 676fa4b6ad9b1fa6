/// @file test_scenario.cpp
/// Scenario and bike YAML: the shipped files load with the documented values; every broken
/// file in tests/data/scenarios_broken gives an InputError naming file, line and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/simulation/scenario.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

std::string broken(const std::string& name) {
  return std::string(MOTOMU_TEST_DATA_DIR) + "/scenarios_broken/" + name;
}
using test_support::tempPath;
std::string repo(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}

/// The InputError message of loading `path` ("no error" if it loads).
std::string loadError(const std::string& path) {
  try {
    Scenario::fromYamlFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

struct BrokenCase {
  const char* file;      ///< scenario file in scenarios_broken
  const char* location;  ///< "FILE:LINE" that the message must contain
  const char* key;       ///< key the message must name
  const char* text;      ///< part of the explanation
};

class BrokenScenario : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenScenario, MessageNamesFileLineAndKey) {
  const BrokenCase& c = GetParam();
  const std::string msg = loadError(broken(c.file));
  EXPECT_NE(msg.find(c.location), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.text), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BrokenScenario,
    ::testing::Values(
        BrokenCase{"unknown_key.yaml", "unknown_key.yaml:2", "duraton", "unknown key"},
        BrokenCase{"unknown_nested_key.yaml", "unknown_nested_key.yaml:5", "sensors.noise.omgea1",
                   "unknown key"},
        BrokenCase{"out_of_range.yaml", "out_of_range.yaml:2", "initial_speed", "out of range"},
        BrokenCase{"bad_type.yaml", "bad_type.yaml:3", "duration", "expected a number"},
        BrokenCase{"missing_bike.yaml", "missing_bike.yaml:2", "bike", "file not found"},
        BrokenCase{"long_file_name.yaml", "long_file_name.yaml:2", "bike", "file not found"},
        BrokenCase{"friction_order.yaml", "friction_order.yaml:5", "friction[2].t", "increasing"},
        BrokenCase{"friction_lambda_zero.yaml", "friction_lambda_zero.yaml:3",
                   "friction[0].lambda_mux", "out of range"},
        BrokenCase{"bad_rate.yaml", "bad_rate.yaml:4", "sensors.rate", "divide"},
        BrokenCase{"wrong_manoeuvre_key.yaml", "wrong_manoeuvre_key.yaml:4", "manoeuvre.excitation",
                   "unknown key"},
        BrokenCase{"bad_manoeuvre_type.yaml", "bad_manoeuvre_type.yaml:3", "manoeuvre.type",
                   "expected one of"},
        BrokenCase{"excitation_out_of_range.yaml", "excitation_out_of_range.yaml:4",
                   "manoeuvre.excitation", "out of range"},
        BrokenCase{"torque_nan.yaml", "torque_nan.csv:4", "T2", "expected a finite number"},
        BrokenCase{"torque_short.yaml", "torque_short.yaml:4", "manoeuvre.file",
                   "before the scenario duration"},
        BrokenCase{"bike_geometry.yaml", "bad_bike_geometry.yaml:4", "cg_to_rear", "wheelbase"},
        BrokenCase{"negative_seed.yaml", "negative_seed.yaml:2", "seed", "out of range"},
        BrokenCase{"manoeuvre_not_a_map.yaml", "manoeuvre_not_a_map.yaml:2", "manoeuvre",
                   "expected a mapping"}));

TEST(Scenario, MissingFileNamesTheFile) {
  const std::string msg = loadError(broken("does_not_exist.yaml"));
  EXPECT_NE(msg.find("does_not_exist.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(Scenario, PaperSawtoothIsTheFigureTwoManoeuvre) {
  const Scenario s = Scenario::fromYamlFile(repo("benchmarks/scenarios/paper_sawtooth.yaml"));
  EXPECT_EQ(s.manoeuvre.type, ManoeuvreType::kSawtooth);
  EXPECT_DOUBLE_EQ(s.manoeuvre.excitation, 0.8);
  EXPECT_DOUBLE_EQ(s.manoeuvre.sawtooth.segment, 2.0);
  EXPECT_NEAR(s.initial_speed, 20.0, 2.0);
  EXPECT_GE(s.duration, 90.0);
  EXPECT_LE(s.duration, 100.0);
  EXPECT_DOUBLE_EQ(s.sensors.rate, 1000.0);
  EXPECT_DOUBLE_EQ(s.plant.step, 1e-3);
  EXPECT_EQ(s.bike.name, "sport-tourer");
  // lambda_mux 1.0 -> 0.6 -> 1.0 -> 0.4 -> 1.0 -> 0.7 -> 1.0, each level >= 3 pairs (12 s).
  const double levels[] = {1.0, 0.6, 1.0, 0.4, 1.0, 0.7, 1.0};
  ASSERT_EQ(s.friction.size(), 7u);
  for (std::size_t i = 0; i < s.friction.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.friction[i].lambda_mux, levels[i]);
    const double end = i + 1 < s.friction.size() ? s.friction[i + 1].t : s.duration;
    EXPECT_GE(end - s.friction[i].t, 12.0 - 1e-9) << "level " << i;
  }
  EXPECT_GE(s.friction[1].t, 12.0);
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(repo("benchmarks/scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(Scenario::fromYamlFile(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(Scenario, DefaultsAndPathsRelativeToTheFile) {
  const std::string path = tempPath("defaults.yaml");
  { std::ofstream(path) << "duration: 5\n"; }
  const Scenario s = Scenario::fromYamlFile(path);
  EXPECT_EQ(fs::path(s.bike_file).filename(), "sport_tourer.yaml");
  EXPECT_EQ(fs::path(s.front_tyre_file).filename(), "front_120_70_ZR17.tir");
  EXPECT_EQ(fs::path(s.rear_tyre_file).filename(), "rear_180_55_ZR17.tir");
  EXPECT_EQ(s.manoeuvre.type, ManoeuvreType::kSawtooth);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.decimation(), 1);
  EXPECT_EQ(s.name, fs::path(path).stem().string());
}

TEST(Scenario, ExcitationOverride) {
  Scenario s = Scenario::defaults();
  s.setExcitation(0.55);
  EXPECT_DOUBLE_EQ(s.manoeuvre.excitation, 0.55);
  EXPECT_THROW(s.setExcitation(1.5), std::invalid_argument);
  EXPECT_THROW(s.setExcitation(0.0), std::invalid_argument);
  s.manoeuvre.type = ManoeuvreType::kCoastDown;
  EXPECT_THROW(s.setExcitation(0.5), std::invalid_argument);
}

TEST(Scenario, TyreScalingFactorsOverrideThePlantTyres) {
  const std::string path = tempPath("scaling.yaml");
  std::ofstream(path) << "duration: 1\n"
                         "front_tyre_scaling: {LKX: 0.8, lcx: 1.05}\n"
                         "rear_tyre_scaling:\n"
                         "  LFZO: 1.2\n"
                         "  LEX: 0.0\n";
  const Scenario s = Scenario::fromYamlFile(path);
  EXPECT_EQ(s.front_tyre.lkx, 0.8);
  EXPECT_EQ(s.front_tyre.lcx, 1.05);
  EXPECT_EQ(s.front_tyre.lfzo, 1.0);
  EXPECT_EQ(s.rear_tyre.lfzo, 1.2);
  EXPECT_EQ(s.rear_tyre.lex, 0.0);
  EXPECT_EQ(s.rear_tyre.lkx, 1.0);

  Scenario d = Scenario::defaults();
  d.setTyreScaling("both", "LHX", 0.5);
  EXPECT_EQ(d.front_tyre.lhx, 0.5);
  EXPECT_EQ(d.rear_tyre.lhx, 0.5);
  d.setTyreScaling("rear", "lvx", 2.0);
  EXPECT_EQ(d.front_tyre.lvx, 1.0);
  EXPECT_EQ(d.rear_tyre.lvx, 2.0);
  EXPECT_THROW(d.setTyreScaling("middle", "LKX", 1.0), std::invalid_argument);
  EXPECT_THROW(d.setTyreScaling("both", "LKX", 11.0), std::invalid_argument);
  EXPECT_THROW(d.setTyreScaling("both", "LMUX", 0.5), std::invalid_argument);
  EXPECT_THROW(d.setTyreScaling("both", "LMUY", 0.5), std::invalid_argument);
}

TEST(Scenario, BadTyreScalingNamesFileLineAndKey) {
  struct Case {
    const char* yaml;
    const char* location;
    const char* key;
    const char* text;
  };
  for (const Case& c : {
           Case{"duration: 1\nfront_tyre_scaling: {LMUX: 0.5}\n", ":2", "front_tyre_scaling.LMUX",
                "friction schedule"},
           Case{"duration: 1\nrear_tyre_scaling:\n  LKX: 0.9\n  LMUY: 0.5\n", ":4",
                "rear_tyre_scaling.LMUY", "unknown scaling factor"},
           Case{"duration: 1\nrear_tyre_scaling:\n  LKX: 12\n", ":3", "rear_tyre_scaling.LKX",
                "out of range"},
           Case{"duration: 1\nrear_tyre_scaling: 0.9\n", ":2", "rear_tyre_scaling",
                "expected a mapping"},
       }) {
    const std::string path = tempPath("bad_scaling.yaml");
    std::ofstream(path) << c.yaml;
    const std::string msg = loadError(path);
    EXPECT_NE(msg.find(path + c.location), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.text), std::string::npos) << msg;
  }
}

TEST(Bike, SportTourerHasTheCossalterValues) {
  const BikeParameters b = BikeParameters::fromYamlFile(repo("data/bikes/sport_tourer.yaml"));
  EXPECT_DOUBLE_EQ(b.mass, 270.0);
  EXPECT_DOUBLE_EQ(b.wheelbase, 1.448);
  EXPECT_DOUBLE_EQ(b.cg_to_rear, 0.688);
  EXPECT_DOUBLE_EQ(b.cg_height, 0.640);
  EXPECT_DOUBLE_EQ(b.inertia_front, 0.600);
  EXPECT_DOUBLE_EQ(b.inertia_rear, 0.800);
  EXPECT_DOUBLE_EQ(b.radius_front, 0.294);
  EXPECT_DOUBLE_EQ(b.radius_rear, 0.299);
  EXPECT_NO_THROW(b.validate());
}

TEST(Bike, TouringBikeIsHeavierAndLonger) {
  const BikeParameters t = BikeParameters::fromYamlFile(repo("data/bikes/touring.yaml"));
  const BikeParameters s = BikeParameters::fromYamlFile(repo("data/bikes/sport_tourer.yaml"));
  EXPECT_GT(t.mass, s.mass);
  EXPECT_GT(t.wheelbase, s.wheelbase);
  EXPECT_NO_THROW(t.validate());
}

TEST(Bike, ValidateNamesTheField) {
  BikeParameters b;
  b.cg_height = -1.0;
  try {
    b.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cg_height"), std::string::npos) << e.what();
  }
  b = BikeParameters();
  b.cg_to_rear = b.wheelbase;  // c.g. above the front contact: a = 0
  EXPECT_THROW(b.validate(), std::invalid_argument);
}

TEST(Bike, MissingRequiredKeyIsNamed) {
  const std::string path = tempPath("bike_missing.yaml");
  { std::ofstream(path) << "name: x\nmass: 200\n"; }
  try {
    BikeParameters::fromYamlFile(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'wheelbase'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bike_missing.yaml"), std::string::npos);
  }
}

TEST(TorqueTable, InterpolatesLinearlyAndHoldsTheEnds) {
  const std::string path = tempPath("torque.csv");
  { std::ofstream(path) << "# comment\r\nT2,t,T1\r\n100,0,0\r\n300,2,-50\r\n"; }
  const TorqueTable table = TorqueTable::fromCsvFile(path);
  double t1 = 0, t2 = 0;
  table.at(0.5, &t1, &t2);
  EXPECT_DOUBLE_EQ(t2, 150.0);
  EXPECT_DOUBLE_EQ(t1, -12.5);
  table.at(5.0, &t1, &t2);
  EXPECT_DOUBLE_EQ(t2, 300.0);
  table.at(-1.0, &t1, &t2);
  EXPECT_DOUBLE_EQ(t2, 100.0);
  EXPECT_DOUBLE_EQ(table.endTime(), 2.0);
}

TEST(TorqueTable, RejectsBadFiles) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"t,T1,T2\n0,0,1\n0,0,2\n", ":3: key 't'"},  // t not increasing
      {"t,T1\n0,0\n", "key 'T2'"},                 // missing column
      {"t,T1,T2,T3\n0,0,0,0\n", "key 'T3'"},       // unknown column
      {"t,T1,T2\n0,0,abc\n", ":2: key 'T2'"},      // not a number
      {"t,T1,T2\n0,0\n", ":2: expected 3"},        // wrong field count
      {"t,T1,T2\n0,inf,0\n", ":2: key 'T1'"},      // infinite
      {"t,T1,T2\n", "no data rows"},               // empty
  };
  for (const Case& c : cases) {
    const std::string path = tempPath("torque_bad.csv");
    { std::ofstream(path) << c.text; }
    try {
      TorqueTable::fromCsvFile(path);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos)
          << e.what() << " for " << c.text;
    }
  }
}

}  // namespace
}  // namespace motomu
