/// @file test_input_limits.cpp
/// Finite but absurd or malformed input is refused where it is read: plausible ranges of the
/// Magic Formula coefficients and scaling factors, the finiteness grid at load time, duplicate
/// YAML keys, a directory where a YAML file is expected, a file name the system refuses, integer
/// ranges named as written, the log reader's byte-order mark and wide headers, and the memory a
/// scenario needs.
#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

const std::string kRearTir = std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir";

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = test_support::testDir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

/// A valid MF 6.1 file with `extra` appended to the [LONGITUDINAL_COEFFICIENTS] section.
std::string tirWith(const std::string& extra) {
  return "[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\n"
         "FNOMIN = 1600\n[LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.6\nPDX1 = 1.2\nPKX1 = 20\n" +
         extra;
}

InputError tirError(const std::string& extra) {
  try {
    MfTyre::fromTir(parseTirText(tirWith(extra), "absurd.tir"));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << extra;
  return InputError("", 0, "", "");
}

TEST(MfPlausibleRanges, AbsurdCoefficientsAreRefusedWithLineAndKey) {
  const struct {
    std::string line, key, what;
  } cases[] = {
      {"PKX2 = 1e308", "PKX2", "in [-1000, 1000], got 1e+308"},
      {"PEX1 = -1e300", "PEX1", "curvature E_x in [-100, 100]"},
      {"LFZO = 1e-300", "LFZO", "scaling of F_z0 in [0.01, 100], got 1e-300"},
      {"LMUX = 1e308", "LMUX", "scaling of mu_x in [0.001, 10]"},
      {"LKX = -1", "LKX", "scaling of K_xk in [0.001, 100], got -1"},
      {"PHX1 = 5", "PHX1", "horizontal shift S_Hx in [-1, 1]"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    const InputError e = tirError(c.line + "\n");
    EXPECT_EQ(e.key(), c.key);
    EXPECT_EQ(e.line(), 11);  // the appended line
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
  }
  // PDX1 and PKX1 of the base text replaced by absurd values.
  std::string text = tirWith("");
  text.replace(text.find("PDX1 = 1.2"), 10, "PDX1 = 1e308");
  try {
    MfTyre::fromTir(parseTirText(text, "pdx1.tir"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "PDX1");
    EXPECT_EQ(e.line(), 9);
  }
  // Every shipped and public sample tyre is inside the ranges.
  for (const auto& dir :
       {fs::path(MOTOMU_SHARED_TYRES_DIR), fs::path(MOTOMU_DATA_DIR) / "data/tyres"}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".tir") continue;
      SCOPED_TRACE(entry.path().string());
      const MfTyre t = MfTyre::fromFile(entry.path().string());
      EXPECT_EQ(t.firstNonFiniteOutput(), "");
    }
  }
}

TEST(MfPlausibleRanges, ScalingOverridesAreRangeChecked) {
  MfTyre t = MfTyre::fromFile(kRearTir);
  for (const auto& [name, value] :
       {std::pair{"LMUX", 1e308}, std::pair{"LKX", -1.0}, std::pair{"LFZO", 1e-300},
        std::pair{"LMUX", 0.0}, std::pair{"LCX", 1e6}}) {
    SCOPED_TRACE(name);
    const double before = t.scaling(name);
    try {
      t.setScaling(name, value);
      FAIL() << "accepted " << name << " = " << value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
    }
    EXPECT_EQ(t.scaling(name), before);  // unchanged
  }
  t.setScaling("LMUX", 1e-3);  // the bounds themselves are accepted
  t.setScaling("LKX", 100.0);
  EXPECT_EQ(t.firstNonFiniteOutput(), "");
}

TEST(MfPlausibleRanges, NonFiniteOutputsAreFoundOnTheLoadGrid) {
  MfTyre t = MfTyre::fromFile(kRearTir);
  EXPECT_EQ(t.firstNonFiniteOutput(), "");
  // Out of range values set directly (not through the reader) overflow the MF: the grid check
  // names the output and the point.
  t.pkx1 = 1e308;
  t.pkx2 = 1e308;
  const std::string bad = t.firstNonFiniteOutput();
  EXPECT_NE(bad.find(" at F_z = "), std::string::npos) << bad;
  EXPECT_NE(bad.find("kappa = "), std::string::npos) << bad;
  MfTyre u = MfTyre::fromFile(kRearTir);
  u.lfzo = 0.0;
  EXPECT_NE(u.firstNonFiniteOutput(), "");
}

TEST(StrictYaml, DuplicateKeysAreRefusedNamingBothLines) {
  const std::string path = writeFile("dup.yaml",
                                     "name: x\ninitial_speed: 20.0\nsensors:\n  rate: 100\n"
                                     "initial_speed: 30.0\n");
  try {
    loadYamlFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.key(), "initial_speed");
    EXPECT_NE(std::string(e.what()).find("defined twice (first at line 2)"), std::string::npos)
        << e.what();
  }
  // Nested mappings, flow mappings and mappings inside lists.
  const std::string nested =
      writeFile("nested.yaml", "friction:\n  - {t: 0, lambda_mux: 1, t: 5}\n");
  try {
    loadYamlFile(nested);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "friction[0].t");
    EXPECT_EQ(e.line(), 2);
  }
  const std::string deep = writeFile("deep.yaml", "options:\n  q:\n    a: 1\n    a: 2\n");
  EXPECT_THROW(loadYamlFile(deep), InputError);
  // The same key in two different mappings is fine.
  EXPECT_NO_THROW(loadYamlFile(writeFile("ok.yaml", "a: {x: 1}\nb: {x: 2}\n")));
  // A whole scenario with a duplicate is refused (no silent first-wins).
  const std::string scenario =
      writeFile("scenario_dup.yaml", "duration: 2\ninitial_speed: 20.0\ninitial_speed: 30.0\n");
  EXPECT_THROW(Scenario::fromYamlFile(scenario), InputError);
}

TEST(StrictYaml, ADirectoryIsRefusedWithItsName) {
  const std::string dir = test_support::testDir().string();
  try {
    loadYamlFile(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir);
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Scenario::fromYamlFile(dir), InputError);
}

TEST(StrictYaml, AFileNameTheSystemRefusesIsAnInputError) {
  // A component longer than NAME_MAX (255) makes std::filesystem's throwing queries raise
  // filesystem_error (ENAMETOOLONG); a reader of user input reports it as a missing file.
  const std::string long_name(300, 'b');
  for (const std::string key : {"bike", "front_tyre", "rear_tyre"}) {
    const std::string path =
        writeFile("scenario_long_" + key + ".yaml", key + ": " + long_name + ".yaml\n");
    try {
      Scenario::fromYamlFile(path);
      ADD_FAILURE() << key << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(loadYamlFile((test_support::testDir() / (long_name + ".yaml")).string()),
               InputError);
}

TEST(StrictYaml, IntegerRangeErrorsShowTheValueAsWritten) {
  const std::string path = writeFile("seed.yaml", "seed: 99999999999999999999\n");
  const ConfigMap map(loadYamlFile(path), path);
  try {
    map.integer("seed", 1, 0, 2147483647);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("value 99999999999999999999 out of range [0, 2147483647]"),
              std::string::npos)
        << msg;
    EXPECT_EQ(msg.find("-9223372036854775808"), std::string::npos) << msg;
  }
}

TEST(LogReader, ByteOrderMarkIsStripped) {
  const std::string path = writeFile(
      "bom.csv", "\xEF\xBB\xBFt,T1,T2,ax,omega1,omega2\n0,0,0,0,60,60\n0.01,0,0,0,60,60\n");
  const MeasurementLog log = readLogCsv(path);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[1].t, 0.01);
}

TEST(LogReader, WideHeaderIsLinearAndDuplicatesNameBothColumns) {
  // 200,000 columns: the duplicate check is a hash map (it was quadratic: 24 s). Process CPU
  // time, not wall time (the machine may be loaded): ~0.3 s here, a sanitizer build a few
  // times that, the quadratic check minutes.
  std::string header = "t,T1,T2,ax,omega1,omega2";
  for (int i = 0; i < 200000; ++i) header += ",c" + std::to_string(i);
  const std::string wide = writeFile("wide.csv", header + "\n");
  const std::clock_t c0 = std::clock();
  const MeasurementLog log = readLogCsv(wide);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  EXPECT_TRUE(log.samples.empty());
  EXPECT_LT(cpu_s, 5.0);
  const std::string dup = writeFile("dup.csv", "t,T1,T2,ax,omega1,omega2,T1\n");
  try {
    readLogCsv(dup);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "T1");
    EXPECT_NE(std::string(e.what()).find("columns 2 and 7"), std::string::npos) << e.what();
  }
}

TEST(ScenarioMemory, ARunThatCannotFitIsRefusedBeforeItStarts) {
  const std::string path =
      writeFile("huge.yaml", "duration: 36000\nstep: 0.00001\nsensors:\n  rate: 100000\n");
  try {
    Scenario::fromYamlFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "duration");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
  Scenario s = Scenario::defaults();
  EXPECT_LT(s.estimatedLogBytes(), 1e8);
  s.duration = 36000;
  s.plant.step = 1e-5;
  s.sensors.rate = 100000;
  EXPECT_GT(s.estimatedLogBytes(), Scenario::memoryBudgetBytes());
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace motomu
