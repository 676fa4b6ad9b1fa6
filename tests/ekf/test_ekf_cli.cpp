/// @file test_ekf_cli.cpp
/// `motomu estimate` end to end (the MOTOMU_CLI binary): output format, one row per sample,
/// --estimator and --config, and clear errors for a log missing a column, an unknown
/// estimator name, both --estimator and --config.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

using CommandResult = test_support::CliResult;
using test_support::runCli;

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class EstimateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test_support::testDir();  // the suite's: removed when the suite ends
    Scenario s = Scenario::defaults();
    s.duration = 3.0;
    s.friction = {{1.5, 0.6}};
    const SimulationResult sim = simulate(s);
    samples_ = sim.log.samples.size();
    writeLogCsv(sim.log, (dir_ / "log.csv").string());
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  static fs::path dir_;
  static size_t samples_;
};
fs::path EstimateCli::dir_;
size_t EstimateCli::samples_ = 0;

TEST_F(EstimateCli, WritesOneRowPerSampleForEachShippedEkf) {
  for (const std::string name : {"ekf-paper", "ekf"}) {
    const std::string out = path("est_" + name + ".csv");
    const CommandResult r =
        runCli("estimate --log " + path("log.csv") + " --estimator " + name + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.all();
    EXPECT_NE(r.all().find("final"), std::string::npos) << r.all();
    EXPECT_NE(r.all().find("update_us"), std::string::npos) << r.all();
    EXPECT_NE(r.all().find("gated"), std::string::npos) << r.all();
    const std::vector<std::string> lines = readLines(out);
    ASSERT_EQ(lines.size(), samples_ + 1);
    EXPECT_EQ(lines[0], "t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us");
    // Every row: 8 fields, finite numbers, a known status word.
    for (size_t i = 1; i < lines.size(); ++i) {
      std::stringstream ss(lines[i]);
      std::vector<std::string> f;
      for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
      ASSERT_EQ(f.size(), 8u) << lines[i];
      for (int c : {0, 1, 2, 3, 4, 5, 7}) {
        EXPECT_TRUE(std::isfinite(std::strtod(f[c].c_str(), nullptr))) << lines[i];
      }
      const std::string& st = f[6];
      EXPECT_TRUE(st == "ok" || st == "gated" || st == "hold" || st == "missing" ||
                  st == "failed" || st == "timeout")
          << st;
    }
  }
}

TEST_F(EstimateCli, ConfigFileGivesTheSameEstimatesAsTheName) {
  const std::string by_name = path("by_name.csv"), by_config = path("by_config.csv");
  ASSERT_EQ(runCli("estimate --log " + path("log.csv") + " --estimator ekf -q --out " + by_name)
                .exit_code,
            0);
  ASSERT_EQ(runCli("estimate --log " + path("log.csv") + " --config " + MOTOMU_DATA_DIR +
                   "/benchmarks/estimators/ekf.yaml -q --out " + by_config)
                .exit_code,
            0);
  const auto a = readLines(by_name), b = readLines(by_config);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    // Compare all columns but update_us (wall time).
    EXPECT_EQ(a[i].substr(0, a[i].rfind(',')), b[i].substr(0, b[i].rfind(','))) << i;
  }
}

TEST_F(EstimateCli, LogMissingAColumnIsAClearError) {
  // Drop the omega2 column.
  const std::vector<std::string> lines = readLines(path("log.csv"));
  std::ofstream bad(path("no_omega2.csv"));
  for (const std::string& line : lines) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
    std::string out;
    for (size_t c = 0; c < f.size(); ++c) {
      if (c == 5) continue;  // t,T1,T2,ax,omega1,omega2,...
      out += (out.empty() ? "" : ",") + f[c];
    }
    bad << out << "\n";
  }
  bad.close();
  const CommandResult r =
      runCli("estimate --log " + path("no_omega2.csv") + " --estimator ekf --out " + path("x.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.all().find("omega2"), std::string::npos) << r.all();
  EXPECT_NE(r.all().find("no_omega2.csv"), std::string::npos) << r.all();
}

TEST_F(EstimateCli, BadEstimatorArgumentsAreClearErrors) {
  CommandResult r = runCli("estimate --log " + path("log.csv") +
                           " --estimator no-such-filter --out " + path("x.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.all().find("no-such-filter"), std::string::npos) << r.all();
  EXPECT_NE(r.all().find("ekf-paper"), std::string::npos) << r.all();  // lists the names

  // Usage errors are bad input too: status 2 (not CLI11's own codes). (Neither --estimator
  // nor --config: the shipped default, tests/harness/test_estimate_model_cli.cpp.)
  r = runCli("estimate --log " + path("log.csv") + " --estimator ekf --config " + MOTOMU_DATA_DIR +
             "/benchmarks/estimators/ekf.yaml --out " + path("x.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.all().find("excludes"), std::string::npos) << r.all();

  r = runCli("estimate --help");
  EXPECT_EQ(r.exit_code, 0) << r.all();

  // A config with a bad option: exit 2, the message names the key.
  std::ofstream cfg(path("bad.yaml"));
  cfg << "type: ekf\nmodel: {simplified_mf: {}}\noptions:\n  q_mu: -1\n";
  cfg.close();
  r = runCli("estimate --log " + path("log.csv") + " --config " + path("bad.yaml") + " --out " +
             path("x.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.all().find("options.q_mu"), std::string::npos) << r.all();
  EXPECT_NE(r.all().find("bad.yaml:4"), std::string::npos) << r.all();
}

}  // namespace
}  // namespace motomu

namespace motomu {
namespace {

TEST_F(EstimateCli, StiffnessColumnsFollowTheEstimatedScales) {
  for (const bool per_tyre : {false, true}) {
    const std::string cfg = path(per_tyre ? "ekf_k2.yaml" : "ekf_k.yaml");
    std::ofstream(cfg) << "type: ekf\noptions: {slip_stiffness: {mode: estimate, per_tyre: "
                       << (per_tyre ? "true" : "false") << "}}\n";
    const std::string out = path(per_tyre ? "est_k2.csv" : "est_k.csv");
    const CommandResult r =
        runCli("estimate --log " + path("log.csv") + " --config " + cfg + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.all();
    EXPECT_NE(r.all().find(per_tyre ? "final      k2 =" : "final      k ="), std::string::npos)
        << r.all();
    const std::vector<std::string> lines = readLines(out);
    ASSERT_EQ(lines.size(), samples_ + 1);
    EXPECT_EQ(lines[0], per_tyre ? "t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us,k1,k2,"
                                   "k1_sigma,k2_sigma,k_learned"
                                 : "t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us,k,"
                                   "k_sigma,k_learned");
    std::stringstream ss(lines.back());
    std::vector<std::string> f;
    for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
    ASSERT_EQ(f.size(), per_tyre ? 13u : 11u) << lines.back();
    const double k = std::strtod(f[8].c_str(), nullptr);
    EXPECT_GE(k, 0.5);
    EXPECT_LE(k, 1.6);
  }
}

}  // namespace
}  // namespace motomu

namespace motomu {
namespace {

TEST_F(EstimateCli, OffsetColumnsFollowWhenTheOffsetIsEstimated) {
  const std::string cfg = path("ekf_offset.yaml");
  std::ofstream(cfg) << "type: ekf\noptions: {ax_offset: {mode: estimate}, slip_stiffness: "
                        "{mode: estimate}}\n";
  const std::string out = path("est_offset.csv");
  const CommandResult r =
      runCli("estimate --log " + path("log.csv") + " --config " + cfg + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.all().find("final      a_x offset ="), std::string::npos) << r.all();
  const std::vector<std::string> lines = readLines(out);
  ASSERT_EQ(lines.size(), samples_ + 1);
  EXPECT_EQ(lines[0],
            "t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us,k,k_sigma,k_learned,ax_offset,"
            "ax_offset_sigma");
  std::stringstream ss(lines.back());
  std::vector<std::string> f;
  for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
  ASSERT_EQ(f.size(), 13u) << lines.back();
  EXPECT_TRUE(std::isfinite(std::strtod(f[11].c_str(), nullptr))) << lines.back();
  EXPECT_GT(std::strtod(f[12].c_str(), nullptr), 0.0) << lines.back();
}

}  // namespace
}  // namespace motomu
