/// @file test_estimate_model_cli.cpp
/// `motomu estimate --bike/--front-tyre/--rear-tyre` end to end: the model line on stderr
/// (stdout unchanged), the model changing the estimates, a fitted-file model refitted on
/// another bike, a tyre without --bike on the config's bike, errors naming the file (exit 2),
/// and the default estimator (kDefaultEstimator) picked up from the data directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::runCli;

std::string data(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}

class EstimateModelCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test_support::testDir();
    Scenario s = Scenario::defaults();
    s.duration = 3.0;
    writeLogCsv(simulate(s).log, (dir_ / "log.csv").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  /// `motomu estimate --log log.csv ARGS --out NAME`.
  static CliResult estimate(const std::string& args, const std::string& out = "est.csv") {
    return runCli("estimate --log '" + path("log.csv") + "' " + args + " --out '" + path(out) +
                  "'");
  }
  static fs::path dir_;
};
fs::path EstimateModelCli::dir_;

TEST_F(EstimateModelCli, PrintsTheModelAndUsesTheGivenBike) {
  const CliResult plain = estimate("--estimator ekf", "plain.csv");
  ASSERT_EQ(plain.exit_code, 0) << plain.all();
  EXPECT_NE(plain.err.find("motomu estimate: model: bike sport-tourer ("), std::string::npos)
      << plain.err;
  EXPECT_NE(plain.err.find("rear_180_55_ZR17.tir on both wheels (same_tyres)"), std::string::npos)
      << plain.err;
  const CliResult touring =
      estimate("--estimator ekf --bike '" + data("data/bikes/touring.yaml") + "'", "touring.csv");
  ASSERT_EQ(touring.exit_code, 0) << touring.all();
  EXPECT_NE(touring.err.find("motomu estimate: model: bike touring ("), std::string::npos)
      << touring.err;
  EXPECT_NE(touring.err.find("touring.yaml"), std::string::npos) << touring.err;
  // stdout keeps its format: the summary starts with the estimator line either way.
  EXPECT_EQ(touring.out.rfind("estimator  ekf (type ekf, ", 0), 0u) << touring.out;
  EXPECT_EQ(touring.out.find("model:"), std::string::npos) << touring.out;
  // The bike is in the model: other loads, other estimates.
  EXPECT_NE(test_support::readTextFile(path("plain.csv")),
            test_support::readTextFile(path("touring.csv")));
  // --quiet: no model line, no summary.
  const CliResult quiet = estimate("--estimator ekf --quiet", "quiet.csv");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.all();
  EXPECT_EQ(quiet.all(), "");
}

TEST_F(EstimateModelCli, AFittedFileModelIsRefittedForAnotherBike) {
  const CliResult shipped = estimate("--estimator mhe-fitted", "fitted.csv");
  ASSERT_EQ(shipped.exit_code, 0) << shipped.all();
  EXPECT_NE(shipped.err.find("simplified MF file"), std::string::npos) << shipped.err;
  EXPECT_NE(shipped.err.find("simplified_sport_tourer.yaml"), std::string::npos) << shipped.err;
  const CliResult touring = estimate(
      "--estimator mhe-fitted --bike '" + data("data/bikes/touring.yaml") + "'", "refit.csv");
  ASSERT_EQ(touring.exit_code, 0) << touring.all();
  EXPECT_NE(touring.err.find("bike touring"), std::string::npos) << touring.err;
  EXPECT_NE(touring.err.find("simplified MF per tyre fitted at construction (instead of the "
                             "config's simplified_mf_file"),
            std::string::npos)
      << touring.err;
}

TEST_F(EstimateModelCli, ATyreWithoutBikeKeepsTheConfigsBike) {
  const std::string front = data("data/tyres/rear_180_55_ZR17.tir");
  const CliResult r = estimate("--estimator mhe --front-tyre '" + front + "'", "tyre.csv");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.err.find("bike sport-tourer"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tyres: front " + front + ", rear "), std::string::npos) << r.err;
}

TEST_F(EstimateModelCli, WithoutAnEstimatorTheShippedRecommendedRunsOnTheGivenBike) {
  // The shipped default (benchmarks/estimators/recommended.yaml): the two-timescale estimator,
  // its fast MHE refitted for another bike, the learnt stiffness columns in the CSV.
  const CliResult r =
      estimate("--bike '" + data("data/bikes/touring.yaml") + "'", "recommended.csv");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(
      r.out.rfind(std::string("estimator  ") + kDefaultEstimator + " (type two-timescale, ", 0), 0u)
      << r.out;
  EXPECT_NE(r.err.find("bike touring"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simplified MF per tyre fitted at construction"), std::string::npos)
      << r.err;
  const std::string csv = test_support::readTextFile(path("recommended.csv"));
  EXPECT_EQ(csv.rfind("t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us,k1,k2,", 0), 0u)
      << csv.substr(0, 200);
}

TEST_F(EstimateModelCli, BadBikeOrTyreFilesNameTheFile) {
  const std::string missing = path("no_such_bike.yaml");
  CliResult r = estimate("--estimator ekf --bike '" + missing + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--bike"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;

  // A bike file with an out-of-range field: file, line and key.
  std::ofstream(path("heavy.yaml"))
      << test_support::readTextFile(data("data/bikes/touring.yaml")) << "\n";
  std::string text = test_support::readTextFile(path("heavy.yaml"));
  text.replace(text.find("mass: 335.9"), 11, "mass: -3.0");
  std::ofstream(path("heavy.yaml")) << text;
  r = estimate("--estimator ekf --bike '" + path("heavy.yaml") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find(path("heavy.yaml") + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key 'mass'"), std::string::npos) << r.err;

  // A tyre file that is no .tir; a directory as tyre.
  std::ofstream(path("bad.tir")) << "[MODEL]\nFITTYP = 61\nPKX1 = oops\n";
  r = estimate("--estimator mhe --rear-tyre '" + path("bad.tir") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find(path("bad.tir") + ":"), std::string::npos) << r.err;
  r = estimate("--estimator mhe --front-tyre '" + dir_.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
}

/// A data directory holding the real data and a copy of ekf.yaml as the default estimator.
class DefaultEstimatorCli : public EstimateModelCli {
 protected:
  void SetUp() override {
    root_ = dir_ / "data_dir";
    fs::remove_all(root_);
    fs::create_directories(root_ / "benchmarks" / "estimators");
    fs::create_directory_symlink(fs::path(data("data")), root_ / "data");
    ::setenv("MOTOMU_DATA_DIR", root_.c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("MOTOMU_DATA_DIR");
    fs::remove_all(root_);
  }
  fs::path root_;
};

TEST_F(DefaultEstimatorCli, WithoutEstimatorTheDefaultIsUsedOrNamed) {
  CliResult r = estimate("", "default.csv");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(
      r.err.find(std::string("the default estimator '") + kDefaultEstimator + "' is not installed"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("key '--estimator/--config'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find((root_ / "benchmarks" / "estimators").string()), std::string::npos) << r.err;
  std::string config = test_support::readTextFile(data("benchmarks/estimators/ekf.yaml"));
  config.replace(config.find("name: ekf"), 9, "name: default-under-test");
  std::ofstream(root_ / "benchmarks" / "estimators" / (std::string(kDefaultEstimator) + ".yaml"))
      << config;
  r = estimate("--bike '" + data("data/bikes/touring.yaml") + "'", "default.csv");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(r.out.rfind("estimator  default-under-test (type ekf, ", 0), 0u) << r.out;
  EXPECT_NE(r.err.find("bike touring"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace motomu

namespace motomu {
namespace {

TEST(EstimateFused, ALogWithoutRoadConditionsIsRefusedNotRunUnfused) {
  const auto dir = test_support::testDir();
  const std::string scenario = (dir / "s.yaml").string(), log = (dir / "log.csv").string(),
                    wet = (dir / "wet.csv").string(), out = (dir / "est.csv").string();
  std::ofstream(scenario) << "name: s\nduration: 1.0\nroad:\n  segments:\n    - {t: 0.0, surface: "
                             "asphalt, water_mm: 0.5}\n";
  ASSERT_EQ(runCli("simulate '" + scenario + "' --out '" + log + "'").exit_code, 0);
  auto r = runCli("estimate --estimator ekf-fused --log '" + log + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("log.csv:1: key 'wet_class'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // With the columns (simulate --wetness) it runs.
  const std::string model = std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml";
  ASSERT_EQ(
      runCli("simulate '" + scenario + "' --wetness '" + model + "' --out '" + wet + "'").exit_code,
      0);
  r = runCli("estimate --estimator ekf-fused --log '" + wet + "' --out '" + out + "' --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.all();
}

}  // namespace
}  // namespace motomu
