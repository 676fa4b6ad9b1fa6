/// @file test_log_format.cpp
/// Log descriptions and the zero-order-hold import (docs/log_import.md); the Python tests add
/// the end-to-end checks against simulated logs and the CLI.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/log/log_format.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;

fs::path writeFile(const std::string& name, const std::string& text) {
  return motomu::test_support::writeTempFile(name, text);
}

const char* kDescription = R"(rate: 1000
max_hold: 0.004
time: {column: ms, unit: ms}
signals:
  ax: {column: a, unit: g}
  omega1: {column: v, unit: km/h, radius: 0.25}
  omega2: {column: n, unit: rpm}
  T1: {brake_pressure: p, unit: bar, gain: 20}
  T2: {column: tq, unit: kN m}
)";

TEST(LogFormat, ConvertsUnitsAndHoldsWithoutLookingAhead) {
  const auto fmt = motomu::LogFormat::fromYamlFile(writeFile("f.yaml", kDescription).string());
  const auto csv =
      writeFile("r.csv", "ms,a,v,n,p,tq\n10,1,9,60,2,0.5\n13,,18,,,\n13.5,2,,,,\n20,,,,1,1\n");
  motomu::ImportReport report;
  const auto log = motomu::importLog(csv.string(), fmt, &report);
  ASSERT_EQ(log.samples.size(), 11u);
  EXPECT_EQ(report.rows, 4);
  const double g = 9.80665, pi = 3.14159265358979323846;
  // t = 10..20 ms -> 0..10 ms after the first row.
  for (int k = 0; k < 11; ++k) EXPECT_DOUBLE_EQ(log.samples[k].t, k * 1e-3);
  EXPECT_DOUBLE_EQ(log.samples[0].ax, g);
  EXPECT_DOUBLE_EQ(log.samples[3].ax, g);      // 13.5 ms is not used at 13 ms
  EXPECT_DOUBLE_EQ(log.samples[4].ax, 2 * g);  // ... from 14 ms on
  EXPECT_DOUBLE_EQ(log.samples[7].ax, 2 * g);  // held 13.5 -> 17.5 ms
  EXPECT_TRUE(std::isnan(log.samples[8].ax));  // older than max_hold: missing
  EXPECT_TRUE(std::isnan(log.samples[10].ax));
  EXPECT_DOUBLE_EQ(log.samples[0].omega1, 9 / 3.6 / 0.25);
  EXPECT_DOUBLE_EQ(log.samples[3].omega1, 18 / 3.6 / 0.25);
  EXPECT_DOUBLE_EQ(log.samples[0].omega2, 2 * pi);
  EXPECT_DOUBLE_EQ(log.samples[0].T1, -40.0);
  EXPECT_DOUBLE_EQ(log.samples[10].T1, -20.0);
  EXPECT_DOUBLE_EQ(log.samples[0].T2, 500.0);
  EXPECT_EQ(report.missing[2], 3);  // ax: 18, 19, 20 ms
}

void expectError(const std::string& description, const std::string& csv, const std::string& where,
                 const std::string& key) {
  const auto f = writeFile("bad.yaml", description);
  const auto c = writeFile("bad.csv", csv);
  try {
    motomu::importLog(c.string(), motomu::LogFormat::fromYamlFile(f.string()));
    FAIL() << "no error for " << where << " " << key;
  } catch (const motomu::InputError& e) {
    const std::string file = where.substr(0, where.find(':'));
    EXPECT_EQ(fs::path(e.file()).filename().string(), file) << e.what();
    EXPECT_EQ(e.line(), std::stoi(where.substr(where.find(':') + 1))) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(LogFormat, BadInputNamesFileLineAndKey) {
  const std::string good_csv = "ms,a,v,n,p,tq\n0,1,9,60,2,0.5\n1,1,9,60,2,0.5\n";
  std::string d = kDescription;
  expectError(std::string(d).replace(d.find("unit: g"), 7, "unit: G"), good_csv, "bad.yaml:5",
              "signals.ax.unit");
  expectError(std::string(d).replace(d.find("column: n,"), 10, "column: m,"), good_csv,
              "bad.yaml:7", "signals.omega2.column");
  expectError(std::string(d).replace(d.find("  T2:"), std::string::npos, ""), good_csv,
              "bad.yaml:4", "signals.T2");
  expectError(std::string(d).replace(d.find(", radius: 0.25"), 14, ""), good_csv, "bad.yaml:6",
              "signals.omega1.radius");
  expectError(d, "ms,a,v,n,p,tq\n0,1,9,60,2,0.5\n0,1,9,60,2,0.5\n", "bad.csv:3", "ms");
  expectError(d, "ms,a,v,n,p,tq\n0,1,9,60,2,0.5\n1,x,9,60,2,0.5\n", "bad.csv:3", "a");
}

}  // namespace

namespace {

/// The InputError message of importing `csv` with `description`, empty if it was accepted.
std::string importError(const std::string& description, const std::string& csv) {
  try {
    const auto f = motomu::LogFormat::fromYamlFile(writeFile("lim.yaml", description).string());
    motomu::importLog(writeFile("lim.csv", csv).string(), f, nullptr);
  } catch (const motomu::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LogImportLimits, SizeSpanUnitAndHeaderAreCheckedBeforeAllocating) {
  const std::string ok = "ms,a,v,n,p,tq\n10,1,9,60,2,0.5\n11,1,9,60,2,0.5\n";
  ASSERT_EQ(importError(kDescription, ok), "");
  // A last time of 1e15 ms (31 700 years): refused at its line, naming the time unit key.
  std::string e = importError(kDescription, ok + "1e15,1,9,60,2,0.5\n");
  EXPECT_NE(e.find("lim.yaml:3: key 'time.unit'"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4 of"), std::string::npos) << e;
  EXPECT_NE(e.find("24 h"), std::string::npos) << e;
  // `unit: s` for a millisecond column: 10 ms rows become 10 s rows, 10 000 grid steps each.
  std::string desc = kDescription;
  desc.replace(desc.find("unit: ms"), 8, "unit: s");
  std::string rows = "ms,a,v,n,p,tq\n";
  for (int i = 0; i < 200; ++i) rows += std::to_string(10 * i) + ",1,9,60,2,0.5\n";
  e = importError(desc, rows);
  EXPECT_NE(e.find("key 'time.unit'"), std::string::npos) << e;
  EXPECT_NE(e.find("1000 steps"), std::string::npos) << e;
  // Duplicate header columns the format uses, a header without rows, a value that overflows.
  e = importError(kDescription, "ms,a,v,n,p,tq,a\n10,1,9,60,2,0.5,3\n");
  EXPECT_NE(e.find("lim.csv:1: key 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("appears twice in the header (fields 2 and 7)"), std::string::npos) << e;
  e = importError(kDescription, "ms,a,v,n,p,tq\n");
  EXPECT_NE(e.find("lim.csv:1"), std::string::npos) << e;
  EXPECT_NE(e.find("no data rows"), std::string::npos) << e;
  e = importError(kDescription, "ms,a,v,n,p,tq\n10,1e308,9,60,2,0.5\n");
  EXPECT_NE(e.find("lim.csv:2: key 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  // A typo key in a signal is named as unknown, not as a missing required one.
  desc = kDescription;
  desc.replace(desc.find("gain: 20"), 8, "Gain: 20");
  e = importError(desc, ok);
  EXPECT_NE(e.find("lim.yaml:8: key 'signals.T1.Gain': unknown key"), std::string::npos) << e;
}

// Found by fuzz_log_import: logged times of 1e15 s kept as_logged at 1 kHz gave a grid
// t_0 + k / rate of equal times (the double spacing at 1e15 is 0.125 s), written with exit 0
// and then refused by the log reader.
TEST(LogImportLimits, LoggedTimesMustResolveTheGrid) {
  std::string desc = kDescription;
  desc.replace(desc.find("unit: ms}"), 9, "unit: s, origin: as_logged}");
  const std::string head = "ms,a,v,n,p,tq\n";
  std::string e = importError(desc, head + "1e15,1,9,60,2,0.5\n1000000000000001,1,9,60,2,0.5\n");
  EXPECT_NE(e.find("lim.yaml:3: key 'time.origin'"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2 of"), std::string::npos) << e;
  // Epoch seconds at 1 kHz are resolved: increasing grid times, kept as logged (0.5 s: 501).
  const auto f = motomu::LogFormat::fromYamlFile(writeFile("lim.yaml", desc).string());
  const auto log = motomu::importLog(
      writeFile("lim.csv", head + "1798000000,1,9,60,2,0.5\n1798000000.5,1,9,60,2,0.5\n").string(),
      f, nullptr);
  ASSERT_EQ(log.samples.size(), 501u);
  for (std::size_t k = 1; k < log.samples.size(); ++k)
    EXPECT_GT(log.samples[k].t, log.samples[k - 1].t) << k;
  EXPECT_DOUBLE_EQ(log.samples.front().t, 1798000000.0);
}

}  // namespace
