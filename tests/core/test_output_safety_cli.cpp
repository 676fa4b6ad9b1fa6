/// @file test_output_safety_cli.cpp
/// Every `motomu` command: an output path that names an input (or another output) is refused
/// before anything is read (exit 2, both options named, the input untouched); a write that
/// fails (the kernel's file-size limit, `ulimit -f`, as a full disk) leaves no file under the
/// final name and no temporary, and names the reason; absurd fit data and PSD segments are
/// refused naming line, column or option.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::readTextFile;
using test_support::runCli;

const std::string kData = MOTOMU_DATA_DIR;

fs::path dir() { return test_support::testDir(); }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string shortScenario();  // below

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// `args` is refused with exit 2 naming both options, and `input` keeps its content.
void expectGuarded(const std::string& args, const std::string& output_option,
                   const std::string& input_option, const fs::path& input) {
  SCOPED_TRACE(args);
  const std::string before = readTextFile(input);
  const CliResult r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("key '" + output_option + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(input_option), std::string::npos) << r.err;
  EXPECT_EQ(readTextFile(input), before);
}

/// No file in `d` whose name holds ".tmp" (a temporary left behind).
void expectNoTemporary(const fs::path& d) {
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(OutputsOverInputs, EveryCommandRefusesBeforeReading) {
  // The guard runs before any input is read: the inputs may hold anything.
  const fs::path a = writeFile("guard/a.csv", "t,T1,T2,ax,omega1,omega2\n0,0,0,0,1,1\n");
  const fs::path f = writeFile("guard/f.yaml", "rate: 1000\n");
  const fs::path y = writeFile("guard/s.yaml", "name: x\n");
  const fs::path w = writeFile("guard/sig.wav", "RIFF not really\n");
  const fs::path t = writeFile("guard/sig.truth.csv", "t,water_height_mm,speed,gear\n");
  const fs::path m = writeFile("guard/model.yaml", "format: motomu-wetness-model-1\n");
  const fs::path tir = writeFile("guard/base.tir", "[MODEL]\n");
  const fs::path out_dir = dir() / "guard" / "report";
  const fs::path in_report = writeFile("guard/report/summary.json", "{}\n");
  const fs::path in_eval = writeFile("guard/eval/summary.csv", "suite\n");
  fs::create_symlink(w, dir() / "guard" / "link.wav");
  const fs::path link = dir() / "guard" / "link.wav";

  expectGuarded("estimate --log " + q(a) + " --format " + q(f) + " --out " + q(f), "--out",
                "--format", f);
  expectGuarded("import " + q(a) + " --format " + q(f) + " --out " + q(a), "--out", "LOG", a);
  expectGuarded("import " + q(a) + " --format " + q(f) + " --out " + q(dir() / "guard/./f.yaml"),
                "--out", "--format", f);
  const std::string fit = "fit --tir " + q(tir) + " --data " + q(a) + " --params LMUX ";
  expectGuarded(fit + "--out " + q(tir), "--out", "--tir", tir);
  expectGuarded(fit + "--out " + q(a), "--out", "--data", a);
  expectGuarded(fit + "--out " + q(dir() / "guard/o.tir") + " --report " + q(a), "--report",
                "--data", a);
  expectGuarded(fit + "--out " + q(dir() / "guard/o.tir") + " --report " + q(dir() / "guard/o.tir"),
                "--report", "--out", tir);
  expectGuarded("fit --simplified --scenario " + q(y) + " --out " + q(y), "--out", "--scenario", y);
  expectGuarded("tune " + q(y) + " --estimator ekf --out " + q(y), "--out", "SUITE", y);
  expectGuarded("tune " + q(y) + " --estimator ekf --out " + q(dir() / "guard/t.yaml") +
                    " --report " + q(dir() / "guard/t.yaml"),
                "--report", "--out", y);
  expectGuarded("run " + q(in_report) + " --out " + q(out_dir), "--out summary.json", "SUITE",
                in_report);
  expectGuarded("merge " + q(in_report) + " --out " + q(out_dir), "--out summary.json", "DIRS",
                in_report);
  expectGuarded("simulate " + q(y) + " --out " + q(y), "--out", "SCENARIO", y);
  expectGuarded("simulate " + q(y) + " --wetness " + q(m) + " --out " + q(m), "--out", "--wetness",
                m);
  expectGuarded("wetness simulate " + q(y) + " --out " + q(y), "--out", "ROAD", y);
  expectGuarded(
      "wetness simulate " + q(y) + " --out " + q(dir() / "guard/n.wav") + " --truth " + q(y),
      "--truth", "ROAD", y);
  expectGuarded("wetness simulate " + q(y) + " --out " + q(dir() / "guard/n.csv") + " --truth " +
                    q(dir() / "guard/n.csv"),
                "--truth", "--out", y);
  expectGuarded("wetness psd " + q(w) + " --out " + q(w), "--out", "SIGNAL", w);
  expectGuarded("wetness psd " + q(link) + " --out " + q(w), "--out", "SIGNAL", w);
  expectGuarded("wetness train " + q(w) + " --out " + q(w), "--out", "RUNS signal", w);
  expectGuarded("wetness train " + q(w) + " --out " + q(t), "--out", "RUNS truth", t);
  const std::string classify = "wetness classify " + q(w) + " --model " + q(m) + " ";
  expectGuarded(classify + "--speed 22 --out " + q(w), "--out", "SIGNAL", w);
  expectGuarded(classify + "--speed 22 --out " + q(m), "--out", "--model", m);
  expectGuarded(classify + "--speed-log " + q(t) + " --out " + q(t), "--out", "--speed-log", t);
  expectGuarded(
      "wetness evaluate " + q(y) + " --model " + q(in_eval) + " --out " + q(dir() / "guard/eval"),
      "--out summary.csv", "--model", in_eval);
}

TEST(OutputsOverInputs, TheFilesAScenarioNamesAreInputsToo) {
  // A scenario whose rear tyre is a copy in the scratch directory: --out may not replace it.
  const fs::path tyre = dir() / "named" / "rear.tir";
  fs::create_directories(tyre.parent_path());
  fs::copy_file(kData + "/data/tyres/rear_180_55_ZR17.tir", tyre,
                fs::copy_options::overwrite_existing);
  std::string text = shortScenario();
  const std::string rear = "rear_tyre: " + kData + "/data/tyres/rear_180_55_ZR17.tir";
  ASSERT_NE(text.find(rear), std::string::npos) << text;
  text.replace(text.find(rear), rear.size(), "rear_tyre: " + tyre.string());
  const fs::path scenario = writeFile("named/scenario.yaml", text);
  expectGuarded("simulate " + q(scenario) + " --out " + q(tyre), "--out", "SCENARIO's rear_tyre",
                tyre);
  expectGuarded("fit --simplified --scenario " + q(scenario) + " --out " + q(tyre), "--out",
                "--scenario's rear_tyre", tyre);
}

/// `motomu ARGS` with the file-size limit of `ulimit -f BLOCKS` (512-byte blocks) and SIGXFSZ
/// ignored: every write past the limit fails with EFBIG, as writes on a full disk fail.
CliResult runLimited(const std::string& args, int blocks) {
  return test_support::runCli(args, "trap '' XFSZ; ulimit -f " + std::to_string(blocks) + "; ");
}

/// A one-second track at 50 kHz (a 200 kB WAV).
fs::path shortTrack() {
  return writeFile("disk/track.yaml",
                   "name: short\nsample_rate_hz: 50000\ntruth_rate_hz: 40\nsegments:\n"
                   "  - {duration_s: 1, water_mm: 0.5, speed_kmh: 80, gear: 4}\n");
}

void expectFailedWrite(const std::string& args, const std::vector<fs::path>& outputs) {
  SCOPED_TRACE(args);
  const CliResult r = runLimited(args, 1);
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  for (const fs::path& p : outputs) EXPECT_FALSE(fs::exists(p)) << p;
  expectNoTemporary(outputs.front().parent_path());
}

/// The paper sawtooth for 2 s at one friction level, with absolute paths to the shipped files.
std::string shortScenario() {
  std::string scenario = readTextFile(kData + "/benchmarks/scenarios/paper_sawtooth.yaml");
  for (std::size_t at; (at = scenario.find("../../data")) != std::string::npos;) {
    scenario.replace(at, 10, kData + "/data");
  }
  scenario.replace(scenario.find("duration: 96.0"), 14, "duration: 2.0");
  scenario = scenario.substr(0, scenario.find("friction:")) +
             "friction:\n  - {t: 0.0, lambda_mux: 1.0}\nseed: 1\n";
  return scenario;
}

TEST(FullDisk, AFailedWriteLeavesNoFileUnderTheFinalName) {
  const fs::path d = dir() / "disk";
  fs::remove_all(d);
  fs::create_directories(d);
  // Inputs, written without a limit.
  const fs::path track = shortTrack();
  const fs::path sig = d / "sig.wav";
  ASSERT_EQ(runCli("wetness simulate " + q(track) + " --out " + q(sig)).exit_code, 0);
  std::string ride = "ms,a,v,n,p,tq\n";
  for (int i = 0; i < 3000; ++i) ride += std::to_string(i) + ",0.1,72,2000,0,0.1\n";
  const fs::path ride_csv = writeFile("disk/ride.csv", ride);
  const fs::path ride_yaml = writeFile("disk/ride.yaml",
                                       "rate: 1000\nmax_hold: 0.004\ntime: {column: ms, unit: ms}\n"
                                       "signals:\n  ax: {column: a, unit: g}\n"
                                       "  omega1: {column: v, unit: km/h, radius: 0.25}\n"
                                       "  omega2: {column: n, unit: rpm}\n"
                                       "  T1: {brake_pressure: p, unit: bar, gain: 20}\n"
                                       "  T2: {column: tq, unit: kN m}\n");
  const fs::path scen = writeFile("disk/scenario.yaml", shortScenario());
  const std::string model = q(kData + "/data/wetness/fender.yaml");

  expectFailedWrite(
      "import " + q(ride_csv) + " --format " + q(ride_yaml) + " --out " + q(d / "log.csv"),
      {d / "log.csv"});
  expectFailedWrite("simulate " + q(scen) + " --out " + q(d / "sim.csv"), {d / "sim.csv"});
  expectFailedWrite("wetness simulate " + q(track) + " --out " + q(d / "w.wav"),
                    {d / "w.wav", d / "w.truth.csv"});
  expectFailedWrite("wetness simulate " + q(track) + " --out " + q(d / "w.csv"),
                    {d / "w.csv", d / "w.truth.csv"});
  expectFailedWrite("wetness psd " + q(sig) + " --segment 8192 --out " + q(d / "psd.csv"),
                    {d / "psd.csv"});
  expectFailedWrite(
      "wetness classify " + q(sig) + " --model " + model + " --speed 22 --out " + q(d / "wet.csv"),
      {d / "wet.csv"});
  expectFailedWrite("fit --tir " + q(kData + "/data/tyres/rear_180_55_ZR17.tir") + " --data " +
                        q(kData + "/data/road_tests/wet_concrete.csv") +
                        " --params LMUX,LKX --out " + q(d / "fit.tir"),
                    {d / "fit.tir"});
  // Without the limit the same commands write their files (the failures above were the limit).
  const CliResult ok =
      runCli("wetness psd " + q(sig) + " --segment 8192 --out " + q(d / "psd.csv"));
  EXPECT_EQ(ok.exit_code, 0) << ok.all();
  EXPECT_TRUE(fs::exists(d / "psd.csv"));
  expectNoTemporary(d);
}

TEST(FitDataRanges, AbsurdValuesAreRefusedWithLineAndColumn) {
  const std::string base = readTextFile(kData + "/data/road_tests/wet_concrete.csv");
  // The 10th line of the file, a data row "Fz,kappa,mu".
  std::size_t start = 0;
  for (int i = 1; i < 10; ++i) start = base.find('\n', start) + 1;
  const std::size_t end = base.find('\n', start);
  const std::string row = base.substr(start, end - start);
  ASSERT_EQ(std::count(row.begin(), row.end(), ','), 2) << row;
  const auto withRow = [&](const std::string& name, const std::string& replacement) {
    return writeFile("fit/" + name, base.substr(0, start) + replacement + base.substr(end));
  };
  const std::string fz = row.substr(0, row.find(','));
  const std::string kappa = row.substr(row.find(',') + 1, row.rfind(',') - row.find(',') - 1);
  const std::string fit = "fit --tir " + q(kData + "/data/tyres/rear_180_55_ZR17.tir") +
                          " --params LMUX,LKX --out " + q(dir() / "fit" / "o.tir") + " --data ";
  struct Case {
    std::string name, row, needle;
  };
  const Case cases[] = {
      {"mu_1e200.csv", fz + "," + kappa + ",1e200", ":10: key 'mu': expected a friction"},
      {"mu_1e100.csv", fz + "," + kappa + ",1e100", ":10: key 'mu'"},
      {"fz_1e10.csv", "1e10," + kappa + ",0.5", ":10: key 'Fz': expected a load in (0, 1e5]"},
      {"fz_5e4.csv", "50000," + kappa + ",0.5", ":10: key 'Fz': expected a load in (0, 16000]"},
      {"kappa_1e300.csv", fz + ",1e300,0.5", ":10: key 'kappa'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const CliResult r = runCli(fit + q(withRow(c.name, c.row)));
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / "fit" / "o.tir"));
  }
}

TEST(PsdSegment, IsBoundedByTheSignalAndTheMemory) {
  const fs::path sig = dir() / "psd" / "sig.wav";
  fs::create_directories(sig.parent_path());
  ASSERT_EQ(runCli("wetness simulate " + q(shortTrack()) + " --out " + q(sig)).exit_code, 0);
  const std::string psd = "wetness psd " + q(sig) + " --out " + q(dir() / "psd" / "p.csv");
  for (const std::string bad : {"200000000", "2000000000", "16777217"}) {
    const CliResult r = runCli(psd + " --segment " + bad);
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_NE(r.err.find("key '--segment': segment: expected at most 16777216"), std::string::npos)
        << r.err;
  }
  const CliResult longer = runCli(psd + " --segment 60000");  // the file has 50,000 samples
  EXPECT_EQ(longer.exit_code, 2) << longer.all();
  EXPECT_NE(longer.err.find("expected at most the 50000 samples"), std::string::npos) << longer.err;
  const CliResult range = runCli(psd + " --segment 20000 --from 0.8");
  EXPECT_EQ(range.exit_code, 2) << range.all();
  EXPECT_NE(range.err.find("expected at most the 10000 samples"), std::string::npos) << range.err;
  EXPECT_FALSE(fs::exists(dir() / "psd" / "p.csv"));
  EXPECT_EQ(runCli(psd + " --segment 50000").exit_code, 0);
}

}  // namespace
}  // namespace motomu
