/// @file test_wetness_limits_cli.cpp
/// `motomu wetness` on hostile numbers: every numeric option and input column has a range
/// (exit 2 naming the option or file, line and key); a window that cannot be classified carries
/// a status that is not `ok`; no `(null)` or `inf` in any output, no NaN beside a class; a model
/// that `train` writes is one its reader accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/signal_io.hpp"

namespace {
using motomu::test_support::readTextFile;
using motomu::test_support::runCli;
namespace fs = std::filesystem;
namespace mw = motomu::wetness;

const fs::path& dir() {
  static const fs::path d = motomu::test_support::scratchDir("wetness_limits");
  return d;
}
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
const std::string kModel = "'" + std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml'";

/// A 3.5 s simulated run (dry, then wet) as WAV with its truth, once.
void simulateRun() {
  static bool done = false;
  if (done) return;
  std::ofstream(dir() / "road.yaml")
      << "name: short\nsegments:\n  - {duration_s: 1.5, water_mm: 0, speed_kmh: 80, gear: 4}\n"
         "  - {duration_s: 2.0, water_mm: 1.0}\n";
  const auto r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " +
                        q(dir() / "run.wav") + " --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  done = true;
}

/// Every data row of a classify output: no (null), no inf, and a row with a class has finite
/// numbers. Returns the statuses in order.
std::vector<std::string> checkClassifyOutput(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,band_power_db,class,water_height_mm,confidence,status,water_probability");
  std::vector<std::string> statuses;
  while (std::getline(in, line)) {
    EXPECT_EQ(line.find("null"), std::string::npos) << line;
    EXPECT_EQ(line.find("inf"), std::string::npos) << line;
    std::vector<std::string> c;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) c.push_back(cell);
    EXPECT_EQ(c.size(), 7u) << line;
    if (c.size() != 7) continue;
    statuses.push_back(c[5]);
    if (c[2] != "unknown") {
      for (int k : {0, 1, 3, 4, 6}) EXPECT_TRUE(std::isfinite(std::stod(c[k]))) << line;
      EXPECT_TRUE(c[5] == "ok" || c[5] == "speed_out_of_range") << line;
    } else {
      EXPECT_NE(c[5], "ok") << line;
    }
  }
  return statuses;
}

TEST(WetnessLimits, NumericOptionsOutOfRangeAreRefusedNamingTheOption) {
  simulateRun();
  const std::string sig = q(dir() / "run.wav");
  struct Case {
    std::string args, key;
  };
  const std::vector<Case> cases = {
      {"classify " + sig + " --model " + kModel + " --speed 22 --volts-per-unit 1e300",
       "--volts-per-unit"},
      {"classify " + sig + " --model " + kModel + " --speed 22 --volts-per-unit nan",
       "--volts-per-unit"},
      {"classify " + sig + " --model " + kModel + " --speed nan", "--speed"},
      {"classify " + sig + " --model " + kModel + " --speed inf", "--speed"},
      {"classify " + sig + " --model " + kModel + " --speed 1e307", "--speed"},
      {"classify " + sig + " --model " + kModel + " --speed -5", "--speed"},
      {"classify " + sig + " --model " + kModel + " --speed 0x10", "--speed"},
      {"psd " + sig + " --volts-per-unit 1e300", "--volts-per-unit"},
      {"psd " + sig + " --overlap nan", "--overlap"},
      {"psd " + sig + " --from nan", "--from"},
      {"train " + sig + " --speed-ref nan", "--speed-ref"},
      {"train " + sig + " --speed-ref 0", "--speed-ref"},
      {"train " + sig + " --speed-ref -5", "--speed-ref"},
      {"train " + sig + " --speed-ref inf", "--speed-ref"},
      {"train " + sig + " --window-s nan", "--window-s"},
      {"train " + sig + " --hop-s 1e300", "--hop-s"},
      {"train " + sig + " --band 100 inf", "--band"},
      {"simulate " + q(dir() / "road.yaml") + " --seed -1", "--seed"},
      {"simulate " + q(dir() / "road.yaml") + " --seed 99999999999999999999", "--seed"},
      {"simulate " + q(dir() / "road.yaml") + " --seed 2147483648", "--seed"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir() / "refused.out";
    fs::remove(out);
    // simulate's outputs are signals, the others' CSV or YAML.
    const std::string ext = c.args.rfind("simulate", 0) == 0 ? ".wav" : ".csv";
    const auto r = runCli("wetness " + c.args + " --out " + q(out.string() + ext));
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.all();
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out.string() + ext)) << c.args;
  }
}

TEST(WetnessLimits, SpeedAndTruthColumnsAreRangeCheckedWithLineAndKey) {
  simulateRun();
  std::ofstream(dir() / "speed_bad.csv") << "t,speed\n0,22\n1,1e307\n2,22\n";
  auto r = runCli("wetness classify " + q(dir() / "run.wav") + " --model " + kModel +
                  " --speed-log " + q(dir() / "speed_bad.csv") + " --out " + q(dir() / "w.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("speed_bad.csv:3: key 'speed'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir() / "w.csv"));
  // A truth file with an absurd water height: refused, no model written.
  std::string truth = readTextFile(dir() / "run.truth.csv");
  const std::size_t row3 = truth.find('\n', truth.find('\n', truth.find('\n') + 1) + 1) + 1;
  const std::size_t c1 = truth.find(',', row3), c2 = truth.find(',', c1 + 1);
  truth.replace(c1 + 1, c2 - c1 - 1, "1e308");
  std::ofstream(dir() / "bad.truth.csv") << truth;
  r = runCli("wetness train " + q(dir() / "run.wav") + "," + q(dir() / "bad.truth.csv") +
             " --out " + q(dir() / "m.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("bad.truth.csv:4: key 'water_height_mm'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir() / "m.yaml"));
}

// Found by fuzz_signal: a truth file whose second row is not after the first was read, and
// at() went back in time from the first row to the second (only the later rows were checked).
TEST(WetnessLimits, TruthAndSpeedTimesMustIncreaseFromTheSecondRowOn) {
  const std::string head = "t,water_height_mm,speed,gear\n";
  const std::vector<std::pair<std::string, int>> cases = {
      {"5,0,20,3\n1,0.05,20,3\n2,0.5,22,4\n", 3},  // the second row before the first
      {"1,0,20,3\n1,0,20,3\n", 3},                 // the second row at the first's time
      {"0,0,20,3\n1,0,20,3\n1,0,20,3\n", 4}};      // a later row (checked before too)
  for (const auto& [rows, line] : cases) {
    std::ofstream(dir() / "t.csv") << head << rows;
    try {
      mw::TruthTrace truth((dir() / "t.csv").string());
      for (double t : {0.0, 1.0, 2.0, 5.0, 10.0}) truth.at(t);
      ADD_FAILURE() << rows << " accepted";
    } catch (const motomu::InputError& e) {
      EXPECT_EQ(e.key(), "t") << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
  std::ofstream(dir() / "s.csv") << "t,speed\n5,20\n1,20\n";
  EXPECT_THROW(mw::SpeedTrace((dir() / "s.csv").string()), motomu::InputError);
}

TEST(WetnessLimits, WindowsWithoutASpeedOrWithAbsurdSamplesAreNeverOk) {
  simulateRun();
  // A speed log with a UTF-8 byte-order mark (as a spreadsheet writes it) is read like a log.
  std::ofstream(dir() / "speed_bom.csv") << "\xEF\xBB\xBFt,speed\n0,22.2\n4,22.2\n";
  auto bom =
      runCli("wetness classify " + q(dir() / "run.wav") + " --model " + kModel + " --speed-log " +
             q(dir() / "speed_bom.csv") + " --out " + q(dir() / "bom.csv"));
  EXPECT_EQ(bom.exit_code, 0) << bom.all();
  // The speed log covers the first 0.5 s only: windows after 1.5 s have no speed.
  std::ofstream(dir() / "speed_short.csv") << "t,speed\n0,22.2\n0.5,22.2\n";
  auto r =
      runCli("wetness classify " + q(dir() / "run.wav") + " --model " + kModel + " --speed-log " +
             q(dir() / "speed_short.csv") + " --out " + q(dir() / "short.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.err.find("bad_speed"), std::string::npos) << r.err;
  const std::vector<std::string> st = checkClassifyOutput(dir() / "short.csv");
  ASSERT_GT(st.size(), 60u);
  EXPECT_EQ(st.front(), "ok");
  EXPECT_EQ(st.back(), "bad_speed");
  // A CSV recording with samples far beyond any sensor's range (1e300 V): flagged, no class.
  {
    std::ofstream csv(dir() / "huge.csv");
    csv << "t,voltage\n";
    for (int i = 0; i < 25000; ++i)
      csv << i / 50000.0 << "," << (i % 7 == 0 ? "1e300" : "0.01") << "\n";
  }
  r = runCli("wetness classify " + q(dir() / "huge.csv") + " --model " + kModel +
             " --speed 22 --out " + q(dir() / "huge_out.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  for (const std::string& s : checkClassifyOutput(dir() / "huge_out.csv"))
    EXPECT_EQ(s, "non_finite");
  r = runCli("wetness psd " + q(dir() / "huge.csv") + " --out " + q(dir() / "huge_psd.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();  // every segment holds such a sample: none is finite
  EXPECT_FALSE(fs::exists(dir() / "huge_psd.csv"));
}

TEST(WetnessLimits, TheClassifierNeverMarksAnUnclassifiableWindowOk) {
  const mw::WetnessModel model =
      mw::WetnessModel::fromYamlFile(std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml");
  std::vector<double> x(25000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.01 * std::sin(0.7 * i) + 1e-3 * (i % 5);
  for (double speed : {std::nan(""), double{INFINITY}, 1e307, -5.0}) {
    mw::StreamingClassifier clf(model, 50000);
    std::vector<mw::WetnessEstimate> out;
    clf.push(x.data(), x.size(), speed, out);
    ASSERT_FALSE(out.empty());
    for (const auto& e : out) {
      EXPECT_EQ(e.status, mw::SignalStatus::kBadSpeed) << speed;
      EXPECT_EQ(e.road_class, mw::RoadClass::kUnknown) << speed;
    }
  }
  // Samples whose band power overflows (1e200 V, past the reader's range check).
  std::vector<double> big(x);
  for (double& v : big) v *= 1e200;
  mw::StreamingClassifier clf(model, 50000);
  std::vector<mw::WetnessEstimate> out;
  clf.push(big.data(), big.size(), 22.0, out);
  ASSERT_FALSE(out.empty());
  for (const auto& e : out) {
    EXPECT_EQ(e.status, mw::SignalStatus::kNonFinite);
    EXPECT_EQ(e.road_class, mw::RoadClass::kUnknown);
  }
}

TEST(WetnessLimits, AModelTheReaderWouldRefuseIsNeverWritten) {
  mw::WetnessModel m =
      mw::WetnessModel::fromYamlFile(std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml");
  // Written, then read back: the same numbers.
  const fs::path good = dir() / "roundtrip.yaml";
  m.writeYamlFile(good.string());
  const mw::WetnessModel back = mw::WetnessModel::fromYamlFile(good.string());
  EXPECT_DOUBLE_EQ(back.band_hi_hz, m.band_hi_hz);
  EXPECT_NEAR(back.height_coeffs[1], m.height_coeffs[1], 1e-9 * std::abs(m.height_coeffs[1]));
  for (auto spoil : {+[](mw::WetnessModel& x) { x.height_coeffs[0] = std::nan(""); },
                     +[](mw::WetnessModel& x) { x.speed_ref_mps = 0; },
                     +[](mw::WetnessModel& x) { x.classes[1].sigma_db = INFINITY; }}) {
    mw::WetnessModel bad = m;
    spoil(bad);
    const fs::path path = dir() / "spoiled.yaml";
    fs::remove(path);
    EXPECT_THROW(bad.writeYamlFile(path.string()), motomu::InputError);
    EXPECT_FALSE(fs::exists(path));
  }
}

TEST(WetnessLimits, TrainWritesAModelItsReaderAccepts) {
  simulateRun();
  const auto r = runCli("wetness train " + q(dir() / "run.wav") + " --out " +
                        q(dir() / "trained.yaml") + " --band 3000 12000");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  const mw::WetnessModel m = mw::WetnessModel::fromYamlFile((dir() / "trained.yaml").string());
  EXPECT_DOUBLE_EQ(m.band_lo_hz, 3000);
  for (double g : m.height_coeffs) EXPECT_TRUE(std::isfinite(g));
}

}  // namespace

namespace {

TEST(WetnessLimits, SizesAndRatesAreCheckedBeforeAnythingIsAllocated) {
  simulateRun();
  struct Case {
    std::string track, key;
  };
  for (const Case& c :
       {Case{"{length_m: 1e7, speed_kmh: 0.001, water_mm: 0, gear: 4}", "segments[0].length_m"},
        Case{"{duration_s: 1e6, water_mm: 0, speed_kmh: 80, gear: 4}", "segments[0].duration_s"}}) {
    std::ofstream(dir() / "long.yaml") << "segments:\n  - " << c.track << "\n";
    const auto r =
        runCli("wetness simulate " + q(dir() / "long.yaml") + " --out " + q(dir() / "long.wav"));
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_NE(r.err.find("long.yaml:2: key '" + c.key + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected at most 1e+09 samples"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / "long.wav"));
  }
  // A CSV signal with a 1e-12 s step (10^12 Hz): refused at its third line.
  std::ofstream(dir() / "fast.csv") << "t,voltage\n0,1\n1e-12,1\n2e-12,1\n";
  auto r = runCli("wetness psd " + q(dir() / "fast.csv") + " --out " + q(dir() / "p.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("fast.csv:3: key 't'"), std::string::npos) << r.err;
  // A WAV cut to half its data chunk.
  const std::string wav = readTextFile(dir() / "run.wav");
  std::ofstream(dir() / "cut.wav", std::ios::binary) << wav.substr(0, wav.size() / 2);
  r = runCli("wetness classify " + q(dir() / "cut.wav") + " --model " + kModel +
             " --speed 22 --out " + q(dir() / "cut.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("cut.wav: a chunk is longer than the file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir() / "cut.csv"));
  // evaluate: a rate too low for the model's band, and a suite with no feasible run.
  for (const auto& [extra, key] :
       {std::pair<std::string, std::string>{"speeds_kmh: [80]\nsample_rate_hz: 20000\n",
                                            "key 'sample_rate_hz'"},
        std::pair<std::string, std::string>{"speeds_kmh: [1]\n", "key 'speeds_kmh'"}}) {
    std::ofstream(dir() / "ev.yaml") << "name: tiny\nseeds: [5]\ngears: [4]\nsegment_s: 2\n"
                                        "water_mm: [0, 1.0]\nwindow_lengths_s: [0.05]\n"
                                     << extra;
    r = runCli("wetness evaluate " + q(dir() / "ev.yaml") + " --model " + kModel);
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_NE(r.err.find("ev.yaml: " + key), std::string::npos) << r.err;
  }
}

}  // namespace
