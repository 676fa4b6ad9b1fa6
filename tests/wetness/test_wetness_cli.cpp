/// `motomu wetness`: the contract's files and columns, bad input (exit 2 naming the file and
/// what was expected), flags for bad signals, bounded memory of `classify` on a long WAV.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "cli_runner.hpp"
#include "motomu/wetness/signal_io.hpp"

namespace {
using motomu::test_support::readTextFile;
using motomu::test_support::runCli;
namespace fs = std::filesystem;

const fs::path& dir() {
  static const fs::path d = motomu::test_support::scratchDir("wetness_cli");
  return d;
}
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string firstLine(const fs::path& p) {
  std::ifstream in(p);
  std::string l;
  std::getline(in, l);
  return l;
}
std::size_t lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string l;
  while (std::getline(in, l)) ++n;
  return n;
}
const std::string kData = MOTOMU_DATA_DIR;

void writeTrack() {
  std::ofstream(dir() / "road.yaml")
      << "name: short\nsegments:\n  - {duration_s: 1.5, water_mm: 0, speed_kmh: 80, gear: 4}\n"
         "  - {duration_s: 1.5, water_mm: 1.0}\n  - {duration_s: 1.5, water_mm: 0}\n";
}
}  // namespace

TEST(WetnessCli, SimulatePsdClassifyRoundTrip) {
  writeTrack();
  auto r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " + q(dir() / "s.wav") +
                  " --truth " + q(dir() / "truth.csv") + " --seed 4");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(firstLine(dir() / "truth.csv"), "t,water_height_mm,speed,gear");
  EXPECT_EQ(lines(dir() / "truth.csv"), 1 + 4.5 * 40 + 1);
  r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " + q(dir() / "s.csv") +
             " --seed 4 --mount engine");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_TRUE(fs::exists(dir() / "s.truth.csv"));
  EXPECT_EQ(firstLine(dir() / "s.csv"), "t,voltage");
  EXPECT_EQ(lines(dir() / "s.csv"), 1 + 225000u);
  for (const char* sig : {"s.wav", "s.csv"}) {
    r = runCli("wetness psd " + q(dir() / sig) + " --out " + q(dir() / "psd.csv") +
               " --segment 1024 --overlap 0.5 --window hann");
    ASSERT_EQ(r.exit_code, 0) << r.all();
    EXPECT_EQ(firstLine(dir() / "psd.csv"), "f_hz,psd");
    EXPECT_EQ(lines(dir() / "psd.csv"), 1 + 513u);
  }
  r = runCli("wetness classify " + q(dir() / "s.wav") + " --model " +
             q(kData + "/data/wetness/fender.yaml") + " --out " + q(dir() / "wet.csv") +
             " --speed-log " + q(dir() / "truth.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(firstLine(dir() / "wet.csv"),
            "t,band_power_db,class,water_height_mm,confidence,status,water_probability");
  // The summary: time per class and the first window that is not dry (the wet segment starts
  // after 1.4 s of dry road).
  EXPECT_NE(r.out.find("classes    dry "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", ponding "), std::string::npos) << r.out;
  const std::size_t at = r.out.find("first wet  window ending at t = ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double first_wet = std::stod(r.out.substr(at + 32));
  EXPECT_GT(first_wet, 1.3) << r.out;
  EXPECT_LT(first_wet, 2.0) << r.out;
  // steady parts: dry, wet/ponding, dry (after the drying tail)
  std::ifstream in(dir() / "wet.csv");
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, p, c;
    std::getline(s, t, ','), std::getline(s, p, ','), std::getline(s, c, ',');
    const double tt = std::stod(t);
    if ((tt > 0.3 && tt < 1.4) || tt > 4.0) {
      EXPECT_EQ(c, "dry") << line;
      ++checked;
    }
    if (tt > 1.8 && tt < 2.9) {
      EXPECT_TRUE(c == "wet" || c == "ponding") << line;
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

TEST(WetnessCli, BadInputExitsTwoNamingTheFile) {
  writeTrack();
  // a rate too low for the band
  {
    motomu::wetness::SignalWriter w((dir() / "low.wav").string(), 8000);
    std::vector<double> x(16000);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.01 * std::sin(i * 0.3);
    w.write(x.data(), x.size());
    w.close();
  }
  auto r = runCli("wetness classify " + q(dir() / "low.wav") + " --model " +
                  q(kData + "/data/wetness/fender.yaml") + " --out " + q(dir() / "w.csv") +
                  " --speed 20");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("low.wav"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sample rate 8000 Hz"), std::string::npos) << r.err;
  // no speed
  r = runCli("wetness classify " + q(dir() / "low.wav") + " --model " +
             q(kData + "/data/wetness/fender.yaml") + " --out " + q(dir() / "w.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  // a CSV with a gap in time
  std::ofstream(dir() / "gap.csv") << "t,voltage\n0,0.1\n0.00002,0.2\n0.00004,0.1\n0.0001,0.3\n";
  // (--segment 8: the default 512 is refused first, longer than these files can be)
  r = runCli("wetness psd " + q(dir() / "gap.csv") + " --segment 8 --out " + q(dir() / "p.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("gap.csv:5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("uniform sampling"), std::string::npos) << r.err;
  std::ofstream(dir() / "text.csv")
      << "t,voltage\n0,0.1\n0.00002,abc\n0.00004,0.1\n0.00006,0.1\n0.00008,0.1\n";
  r = runCli("wetness psd " + q(dir() / "text.csv") + " --segment 8 --out " + q(dir() / "p.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("text.csv:3: key 'voltage'"), std::string::npos) << r.err;
  // a track with an unknown key
  std::ofstream(dir() / "bad_road.yaml")
      << "segments:\n  - {duration_s: 1, water_mm: 0, speed_kmh: 80, gear: 4, wather: 1}\n";
  r = runCli("wetness simulate " + q(dir() / "bad_road.yaml") + " --out " + q(dir() / "x.wav"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("bad_road.yaml:2: key 'segments[0].wather'"), std::string::npos) << r.err;
  r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " + q(dir() / "x.flac"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " + q(dir() / "x.wav") +
             " --mount tank");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  r = runCli("wetness psd " + q(dir() / "missing.wav") + " --out " + q(dir() / "p.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("missing.wav"), std::string::npos) << r.err;
}

TEST(WetnessCli, ConstantAndClippedSignalsAreFlaggedOrErrors) {
  {
    motomu::wetness::SignalWriter w((dir() / "const.wav").string(), 50000);
    std::vector<double> x(50000, 0.0);
    w.write(x.data(), x.size());
    w.close();
  }
  const std::string model = q(kData + "/data/wetness/fender.yaml");
  auto r = runCli("wetness classify " + q(dir() / "const.wav") + " --model " + model + " --out " +
                  q(dir() / "c.csv") + " --speed 22");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.err.find("flagged"), std::string::npos) << r.err;
  const std::string text = readTextFile(dir() / "c.csv");
  EXPECT_NE(text.find(",unknown,nan,0,constant"), std::string::npos) << text.substr(0, 300);
  EXPECT_EQ(text.find(",dry,"), std::string::npos);
  r = runCli("wetness classify " + q(dir() / "const.wav") + " --model " + model + " --out " +
             q(dir() / "c.csv") + " --speed 22 --on-bad-signal error");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("const.wav"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("constant"), std::string::npos) << r.err;
  // The refused run leaves the earlier output as it was (no partial file, no temporary).
  EXPECT_EQ(readTextFile(dir() / "c.csv"), text);
  for (const auto& e : fs::directory_iterator(dir())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(WetnessCli, ClassifyMemoryIsFlatInTheRecordingLength) {
  // 10 s and 200 s WAV files of noise: the peak memory of `classify` differs by < 2 MiB.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0, 0.01);
  auto make = [&](const fs::path& p, std::size_t seconds) {
    motomu::wetness::SignalWriter w(p.string(), 50000);
    std::vector<double> x(50000);
    for (std::size_t s = 0; s < seconds; ++s) {
      for (double& v : x) v = g(rng);
      w.write(x.data(), x.size());
    }
    w.close();
  };
  make(dir() / "short.wav", 10);
  make(dir() / "long.wav", 200);
  auto peak = [&](const fs::path& sig) {
    const std::string cmd = "'" + std::string(MOTOMU_CLI) + "' wetness classify " + q(sig) +
                            " --model " + q(kData + "/data/wetness/fender.yaml") + " --out " +
                            q(dir() / "m.csv") + " --speed 22 2>/dev/null";
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    rusage u{};
    wait4(pid, &status, 0, &u);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return u.ru_maxrss;  // KiB, of the shell's largest child (motomu)
  };
  const long a = peak(dir() / "short.wav"), b = peak(dir() / "long.wav");
  // windows: 0.105 s long, one every 25 ms
  // 39999 segments (500 samples, hop 250): the first result after 20, then every 5
  EXPECT_EQ(lines(dir() / "m.csv"), 1 + (39999 - 20) / 5 + 1);
  EXPECT_LT(b - a, 2048) << "10 s: " << a << " KiB, 200 s: " << b << " KiB";
}

TEST(WetnessCli, TrainFromFilesAndEvaluate) {
  writeTrack();
  for (int seed : {1, 2}) {
    auto r = runCli("wetness simulate " + q(dir() / "road.yaml") + " --out " +
                    q(dir() / ("run" + std::to_string(seed) + ".wav")) + " --seed " +
                    std::to_string(seed));
    ASSERT_EQ(r.exit_code, 0) << r.all();
  }
  auto r =
      runCli("wetness train " + q(dir() / "run1.wav") + " " + q(dir() / "run2.wav") + "," +
             q(dir() / "run2.truth.csv") + " --out " + q(dir() / "model.yaml") + " --mount fender");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(readTextFile(dir() / "model.yaml").find("format: motomu-wetness-model-1"),
            std::string::npos);
  // a model without a wet class cannot be trained
  std::ofstream(dir() / "dry.yaml")
      << "segments:\n  - {duration_s: 3, water_mm: 0, speed_kmh: 80, gear: 4}\n";
  r = runCli("wetness simulate " + q(dir() / "dry.yaml") + " --out " + q(dir() / "dry.wav"));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  r = runCli("wetness train " + q(dir() / "dry.wav") + " --out " + q(dir() / "m2.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("wet class"), std::string::npos) << r.err;
  std::ofstream(dir() / "suite.yaml")
      << "name: tiny\nseeds: [5]\nspeeds_kmh: [80]\ngears: [4]\nsegment_s: 2\n"
         "water_mm: [0, 1.0, 0]\nwindow_lengths_s: [0.05]\n";
  r = runCli("wetness evaluate " + q(dir() / "suite.yaml") + " --model " + q(dir() / "model.yaml") +
             " --out " + q(dir() / "eval"));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  for (const char* f : {"summary.csv", "confusion.csv", "conditions.csv", "delays.csv"})
    EXPECT_TRUE(fs::exists(dir() / "eval" / f)) << f;
  EXPECT_EQ(firstLine(dir() / "eval" / "confusion.csv"), "truth,dry,damp,wet,ponding,unknown");
  EXPECT_EQ(lines(dir() / "eval" / "delays.csv"), 5u);
  EXPECT_NE(r.out.find("| dry |"), std::string::npos) << r.out;
}
