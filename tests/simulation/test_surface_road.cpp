/// @file test_surface_road.cpp
/// Roads with surfaces and water heights: the mu-vs-water relation, the friction schedule the
/// segments give, the scenario keys and their errors (file, line, key).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/surface.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

using test_support::tempPath;

std::string loadError(const std::string& yaml) {
  const std::string path = tempPath("bad.yaml");
  std::ofstream(path) << yaml;
  try {
    Scenario::fromYamlFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SurfaceFriction, FallsSteeplyOverTheFirstTenthsOfAMillimetre) {
  const SurfaceFriction asphalt = builtinSurfaces().at("asphalt");
  EXPECT_DOUBLE_EQ(asphalt.lambdaAt(0.0), asphalt.mu_dry);
  const double loss = asphalt.mu_dry - asphalt.mu_wet;
  // 1 - 1/e of the loss at water_scale_mm, > 95 % by 3 scales, monotone.
  EXPECT_NEAR(asphalt.mu_dry - asphalt.lambdaAt(asphalt.water_scale_mm), loss * (1 - std::exp(-1)),
              1e-12);
  EXPECT_GT(asphalt.mu_dry - asphalt.lambdaAt(0.3), 0.95 * loss);
  double prev = asphalt.lambdaAt(0.0);
  for (double h = 0.01; h < 5.0; h += 0.01) {
    EXPECT_LE(asphalt.lambdaAt(h), prev);
    prev = asphalt.lambdaAt(h);
  }
  EXPECT_NEAR(asphalt.lambdaAt(50.0), asphalt.mu_wet, 1e-12);
}

TEST(SurfaceFriction, SlipperySurfacesAreLowAndGrippyWetOnesHigh) {
  const auto s = builtinSurfaces();
  EXPECT_LT(s.at("oil").lambdaAt(0.0), 0.5);
  EXPECT_LT(s.at("sand").lambdaAt(0.0), 0.5);
  EXPECT_GT(s.at("rough_concrete").lambdaAt(1.0), s.at("asphalt").lambdaAt(1.0) + 0.15);
}

TEST(SurfaceRoad, SegmentsBecomeTheFrictionSchedule) {
  const SurfaceRoad road({{0.0, "asphalt", 0.0},
                          {5.0, "asphalt", 0.5},
                          {8.0, "oil", 0.0},
                          {9.0, "oil", 0.0},
                          {10.0, "asphalt", 0.0}},
                         builtinSurfaces());
  const auto steps = road.frictionSchedule();
  ASSERT_EQ(steps.size(), 4u);  // the repeated oil segment adds no step
  EXPECT_EQ(steps[0].t, 0.0);
  EXPECT_DOUBLE_EQ(steps[0].lambda_mux, 1.0);
  EXPECT_DOUBLE_EQ(steps[1].lambda_mux, builtinSurfaces().at("asphalt").lambdaAt(0.5));
  EXPECT_DOUBLE_EQ(steps[2].lambda_mux, 0.35);
  EXPECT_EQ(steps[3].t, 10.0);
  EXPECT_DOUBLE_EQ(road.waterAt(6.0), 0.5);
  EXPECT_DOUBLE_EQ(road.waterAt(8.5), 0.0);
  EXPECT_EQ(road.segmentAt(-1.0).surface, "asphalt");
  EXPECT_THROW(SurfaceRoad({{1.0, "asphalt", 0.0}}, builtinSurfaces()), std::invalid_argument);
  EXPECT_THROW(SurfaceRoad({{0.0, "gravel", 0.0}}, builtinSurfaces()), std::invalid_argument);
  EXPECT_THROW(SurfaceRoad({{0.0, "asphalt", -1.0}}, builtinSurfaces()), std::invalid_argument);
}

TEST(SurfaceRoad, ScenarioKeysGiveTheScheduleAndCustomSurfaces) {
  const std::string path = tempPath("road.yaml");
  std::ofstream(path) << "duration: 12\n"
                         "road:\n"
                         "  surfaces:\n"
                         "    painted_line: {mu_dry: 0.9, mu_wet: 0.4, water_scale_mm: 0.05}\n"
                         "  segments:\n"
                         "    - {t: 0, surface: asphalt}\n"
                         "    - {t: 4, surface: painted_line, water_mm: 0.2}\n"
                         "    - {t: 6, surface: sand}\n";
  const Scenario s = Scenario::fromYamlFile(path);
  ASSERT_EQ(s.surface.segments().size(), 3u);
  ASSERT_EQ(s.friction.size(), 3u);
  EXPECT_DOUBLE_EQ(s.friction[1].lambda_mux, 0.4 + 0.5 * std::exp(-0.2 / 0.05));
  EXPECT_DOUBLE_EQ(s.surface.waterAt(5.0), 0.2);
  EXPECT_DOUBLE_EQ(s.friction[2].lambda_mux, builtinSurfaces().at("sand").lambdaAt(0.0));
}

TEST(SurfaceRoad, BadKeysNameFileLineAndKey) {
  struct Case {
    const char* yaml;
    const char* line;
    const char* key;
    const char* text;
  };
  for (const Case& c : {
           Case{"duration: 5\nroad:\n  segments:\n    - {t: 1, surface: asphalt}\n", ":4",
                "road.segments[0].t", "t = 0"},
           Case{"duration: 5\nroad:\n  segments:\n    - {t: 0, surface: gravel}\n", ":4",
                "road.segments[0].surface", "unknown surface"},
           Case{"duration: 5\nroad:\n  segments:\n    - {t: 0, water_mm: -1}\n", ":4",
                "road.segments[0].water_mm", "out of range"},
           Case{"duration: 5\nroad:\n  segments:\n    - {t: 0}\n    - {t: 0}\n", ":5",
                "road.segments[1].t", "increasing"},
           Case{"duration: 5\nroad:\n  segments:\n    - {t: 0, wet: 1}\n", ":4",
                "road.segments[0].wet", "unknown key"},
           Case{"duration: 5\nfriction: [{t: 1, lambda_mux: 0.5}]\nroad:\n  segments:\n"
                "    - {t: 0}\n",
                ":5", "road.segments", "either"},
           Case{"duration: 5\nroad:\n  surfaces:\n    x: {mu_dry: 0.5, mu_wet: 0.8}\n", ":4",
                "road.surfaces.x.mu_wet", "mu_dry"},
       }) {
    const std::string msg = loadError(c.yaml);
    EXPECT_NE(msg.find(c.line), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.text), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace motomu

namespace motomu {
namespace {

/// The InputError message of reading the log at path ("" if it reads).
std::string readError(const std::string& path) {
  try {
    readLogCsv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LogConditions, RoundTripOptionalAndChecked) {
  MeasurementLog log;
  for (int k = 0; k < 5; ++k) log.samples.push_back({1e-3 * k, 0, 10, 0.1, 60, 61});
  log.conditions = {{1, 0, 0.0, 0.97, 0.03}, {3, 2, 0.45, 0.91}};  // the second: no water posterior
  const std::string path = tempPath("cond.csv");
  writeLogCsv(log, path);
  const MeasurementLog back = readLogCsv(path);
  ASSERT_EQ(back.conditions.size(), 2u);
  EXPECT_EQ(back.conditions[1].row, 3u);
  EXPECT_EQ(back.conditions[1].wet_class, 2);
  EXPECT_DOUBLE_EQ(back.conditions[1].water_height_mm, 0.45);
  EXPECT_DOUBLE_EQ(back.conditions[0].wet_confidence, 0.97);
  EXPECT_DOUBLE_EQ(back.conditions[0].wet_water_probability, 0.03);
  EXPECT_TRUE(std::isnan(back.conditions[1].wet_water_probability));
  // A log without the water-posterior column reads as unknown (NaN).
  std::ofstream(path) << "t,T1,T2,ax,omega1,omega2,wet_class,water_height_mm,wet_confidence\n"
                         "0,0,0,0,1,1,3,1.2,0.7\n";
  ASSERT_EQ(readLogCsv(path).conditions.size(), 1u);
  EXPECT_TRUE(std::isnan(readLogCsv(path).conditions[0].wet_water_probability));
  std::ofstream(path)
      << "t,T1,T2,ax,omega1,omega2,wet_class,water_height_mm,wet_confidence,wet_water_probability\n"
         "0,0,0,0,1,1,3,1.2,0.7,1.2\n";
  const std::string water_error = readError(path);
  EXPECT_NE(water_error.find("wet_water_probability"), std::string::npos)
      << "wet_water_probability 1.2: " << water_error;
  // Without the columns: no conditions.
  log.conditions.clear();
  writeLogCsv(log, path);
  EXPECT_TRUE(readLogCsv(path).conditions.empty());
  // Bad class and confidence name the column; rows out of order are refused on writing.
  std::ofstream(path) << "t,T1,T2,ax,omega1,omega2,wet_class,water_height_mm,wet_confidence\n"
                         "0,0,0,0,1,1,,,\n0.001,0,0,0,1,1,7,0,0.9\n";
  const std::string class_error = readError(path);
  EXPECT_NE(class_error.find("wet_class"), std::string::npos) << "wet_class 7: " << class_error;
  EXPECT_NE(class_error.find(":3"), std::string::npos) << "wet_class 7: " << class_error;
  std::ofstream(path) << "t,T1,T2,ax,omega1,omega2,wet_class,water_height_mm,wet_confidence\n"
                         "0,0,0,0,1,1,1,0.05,1.5\n";
  EXPECT_THROW(readLogCsv(path), InputError);
  log.conditions = {{3, 0, 0, 1}, {2, 0, 0, 1}};
  EXPECT_THROW(writeLogCsv(log, path), std::invalid_argument);
}

}  // namespace
}  // namespace motomu
