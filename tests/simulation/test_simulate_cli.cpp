/// @file test_simulate_cli.cpp
/// Runs `motomu simulate` (MOTOMU_CLI): the log header and row count, the summary, the
/// --excitation / --seed overrides, and exit code 2 with a file/line/key message on bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/log/log.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

using test_support::CliResult;
using test_support::readTextFile;

fs::path tempDir() { return test_support::testDir(); }

/// A short sawtooth with one friction step, next to the shipped data (default bike/tyres).
std::string shortScenario() {
  const fs::path p = tempDir() / "short.yaml";
  std::ofstream(p) << "name: short\n"
                      "initial_speed: 20\n"
                      "duration: 4\n"
                      "manoeuvre: {type: sawtooth, excitation: 0.7}\n"
                      "friction:\n"
                      "  - {t: 2.0, lambda_mux: 0.6}\n"
                      "seed: 3\n";
  return p.string();
}

TEST(SimulateCli, WritesTheLogAndPrintsTheSummary) {
  const std::string out = (tempDir() / "log.csv").string();
  const CliResult r =
      test_support::runCli("simulate '" + shortScenario() + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t,T1,T2,ax,omega1,omega2,vx,omega1_true,omega2_true,mu_max,lambda_mux,kappa1,"
            "kappa2,Fx1,Fx2,Fz1,Fz2,mu1,mu2");
  const MeasurementLog log = readLogCsv(out);
  EXPECT_EQ(log.samples.size(), 4001u);
  EXPECT_TRUE(log.hasTruth());
  EXPECT_DOUBLE_EQ(log.truth.back().lambda_mux, 0.6);
  for (const char* part :
       {"scenario   short", "speed      min", "friction   mu_max", "2.000 s: 1.00 -> 0.60",
        "manoeuvre  sawtooth, e = 0.700", "segments   2 complete",
        "max|mu_i|/mu_max at each ramp end", "events     none", "4001 rows"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  }
}

TEST(SimulateCli, ExcitationAndSeedOverrides) {
  const std::string a = (tempDir() / "a.csv").string(), b = (tempDir() / "b.csv").string();
  const CliResult ra =
      test_support::runCli("simulate '" + shortScenario() + "' --out '" + a + "' --excitation 0.5");
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_NE(ra.out.find("e = 0.500"), std::string::npos) << ra.out;
  const CliResult rb = test_support::runCli("simulate '" + shortScenario() + "' --out '" + b +
                                            "' --excitation 0.5 --seed 9 --no-truth");
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_NE(rb.out.find("seed 9"), std::string::npos) << rb.out;
  const MeasurementLog la = readLogCsv(a), lb = readLogCsv(b);
  EXPECT_FALSE(lb.hasTruth());
  ASSERT_EQ(la.samples.size(), lb.samples.size());
  EXPECT_EQ(la.samples[100].T2, lb.samples[100].T2);  // same torques
  EXPECT_NE(la.samples[100].ax, lb.samples[100].ax);  // other noise
}

TEST(SimulateCli, ScaleOverridesThePlantTyresAndIsShown) {
  const std::string a = (tempDir() / "scale_a.csv").string();
  const std::string b = (tempDir() / "scale_b.csv").string();
  const CliResult ra = test_support::runCli("simulate '" + shortScenario() + "' --out '" + a + "'");
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_EQ(ra.out.find("scaling"), std::string::npos) << ra.out;  // nothing scaled
  const CliResult rb = test_support::runCli("simulate '" + shortScenario() + "' --out '" + b +
                                            "' --scale LKX=0.8 --scale rear:LCX=1.1");
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_NE(rb.out.find("LCX 1/1.1 LKX 0.8/0.8 (front/rear)"), std::string::npos) << rb.out;
  const MeasurementLog la = readLogCsv(a), lb = readLogCsv(b);
  ASSERT_EQ(la.samples.size(), lb.samples.size());
  EXPECT_NE(la.truth[500].kappa2, lb.truth[500].kappa2);  // softer tyre, more slip

  const std::string out = (tempDir() / "never_scale.csv").string();
  for (const char* bad : {"LMUX=0.5", "LKX", "LKX=abc", "middle:LKX=1", "LQQ=1"}) {
    const CliResult r = test_support::runCli("simulate '" + shortScenario() + "' --out '" + out +
                                             "' --scale '" + bad + "'");
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--scale"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const CliResult mux = test_support::runCli("simulate '" + shortScenario() + "' --out '" + out +
                                             "' --scale LMUX=0.5");
  EXPECT_NE(mux.err.find("friction schedule"), std::string::npos) << mux.err;
}

TEST(SimulateCli, BadInputExitsWithTwoAndNamesFileLineKey) {
  const std::string out = (tempDir() / "never.csv").string();
  const std::string bad =
      std::string(MOTOMU_TEST_DATA_DIR) + "/scenarios_broken/unknown_nested_key.yaml";
  const CliResult r = test_support::runCli("simulate '" + bad + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown_nested_key.yaml:5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key 'sensors.noise.omgea1'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  const CliResult e =
      test_support::runCli("simulate '" + shortScenario() + "' --out '" + out + "' --excitation 2");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("--excitation"), std::string::npos) << e.err;

  const CliResult missing = test_support::runCli("simulate '" + shortScenario() + "'");  // no --out
  EXPECT_NE(missing.exit_code, 0);

  const CliResult nofile =
      test_support::runCli("simulate /nonexistent/scenario.yaml --out '" + out + "'");
  EXPECT_EQ(nofile.exit_code, 2);
  EXPECT_NE(nofile.err.find("/nonexistent/scenario.yaml"), std::string::npos) << nofile.err;
}

}  // namespace
}  // namespace motomu
