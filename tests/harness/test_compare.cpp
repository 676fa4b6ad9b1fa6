/// @file test_compare.cpp
/// Several estimators over one log (harness::compareEstimators, `motomu compare`): the
/// estimates equal a plain replay of each estimator (and `motomu estimate`), for any number of
/// workers; the metrics are the harness's on the truth's friction steps; no estimate column
/// shares a name with a truth column; bad input exits 2 naming file and key; the figure
/// renders without a gnuplot warning.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/compare.hpp"
#include "motomu/harness/replay.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::readTextFile;
using test_support::runCli;

/// The paper sawtooth cut to 14 s: one friction step (at 12 s) in the log.
MeasurementLog shortLog() {
  Scenario s = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                      "/benchmarks/scenarios/paper_sawtooth.yaml");
  s.duration = 14.0;
  return simulate(s).log;
}

std::vector<LoadedEstimator> load(const std::vector<std::string>& names) {
  std::vector<LoadedEstimator> out;
  for (const std::string& n : names) out.push_back(loadEstimator(estimatorConfigPath(n)));
  return out;
}

std::vector<std::string> headerOf(const std::string& csv) {
  std::vector<std::string> columns;
  std::stringstream line(csv.substr(0, csv.find('\n')));
  std::string c;
  while (std::getline(line, c, ',')) columns.push_back(c);
  return columns;
}

class CompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    log_ = new MeasurementLog(shortLog());
    dir_ = test_support::testDir();
    writeLogCsv(*log_, (dir_ / "log.csv").string());
    MeasurementLog recorded = *log_;
    recorded.truth.clear();
    writeLogCsv(recorded, (dir_ / "recorded.csv").string());
  }
  static void TearDownTestSuite() {
    delete log_;
    fs::remove_all(dir_);
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  static MeasurementLog* log_;
  static fs::path dir_;
};
MeasurementLog* CompareTest::log_ = nullptr;
fs::path CompareTest::dir_;

TEST_F(CompareTest, EstimatesEqualAPlainReplayForAnyNumberOfWorkers) {
  std::vector<LoadedEstimator> in_process = load({"ekf", "ekf-paper"});
  std::vector<LoadedEstimator> forked = load({"ekf", "ekf-paper"});
  const Comparison a = compareEstimators(*log_, in_process, 0);
  const Comparison b = compareEstimators(*log_, forked, 2);
  ASSERT_EQ(a.estimators.size(), 2u);
  ASSERT_EQ(b.estimators.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    LoadedEstimator plain = loadEstimator(a.estimators[k].config_path);
    std::vector<double> mu, sigma;
    replayLog(*plain.estimator, *log_, [&](std::size_t, const Estimate& e) {
      mu.push_back(e.mu_max);
      sigma.push_back(e.mu_sigma);
    });
    EXPECT_EQ(a.estimators[k].mu_hat, mu) << a.estimators[k].name;
    EXPECT_EQ(a.estimators[k].mu_sigma, sigma) << a.estimators[k].name;
    EXPECT_EQ(b.estimators[k].mu_hat, mu) << b.estimators[k].name;
    EXPECT_EQ(b.estimators[k].mu_sigma, sigma) << b.estimators[k].name;
  }
  EXPECT_EQ(a.estimators[0].name, "ekf");
  EXPECT_EQ(a.estimators[1].name, "ekf-paper");
  // Every sample's status counted once.
  long total = 0;
  for (const auto& [word, n] : b.estimators[0].statuses) total += n;
  EXPECT_EQ(total, static_cast<long>(log_->samples.size()));
}

TEST_F(CompareTest, MetricsAreTheHarnesssOnTheTruthsSteps) {
  std::vector<LoadedEstimator> est = load({"ekf"});
  const Comparison c = compareEstimators(*log_, est, 0);
  ASSERT_TRUE(c.hasTruth());
  ASSERT_EQ(c.step_times.size(), 1u);
  EXPECT_NEAR(c.step_times[0], 12.0, 1e-9);
  const ComparedEstimator& e = c.estimators[0];
  ASSERT_TRUE(e.metrics.has_value());
  const RunMetrics expected = computeRunMetrics(c.t, c.mu_true, e.mu_hat, {12.0}, MetricOptions{});
  ASSERT_EQ(e.metrics->windows.size(), expected.windows.size());
  EXPECT_EQ(e.metrics->steps, 1);
  for (std::size_t w = 0; w < expected.windows.size(); ++w) {
    EXPECT_EQ(e.metrics->windows[w].delay_s, expected.windows[w].delay_s);
    EXPECT_EQ(e.metrics->windows[w].first_entry_s, expected.windows[w].first_entry_s);
    EXPECT_EQ(e.metrics->windows[w].overestimate_s, expected.windows[w].overestimate_s);
  }
  EXPECT_EQ(e.metrics->rmse, expected.rmse);
  // The step table has one row per window; the summary's metric fields are filled.
  const std::string steps = comparisonWindowsCsv(c);
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 1 + 2);
  EXPECT_NE(comparisonMarkdown(c, "log.csv").find("| ekf | 1 | 12.000 |"), std::string::npos)
      << comparisonMarkdown(c, "log.csv");
}

TEST_F(CompareTest, NoEstimateColumnSharesANameWithATruthColumn) {
  std::vector<LoadedEstimator> est = load({"ekf", "ekf-paper"});
  const Comparison c = compareEstimators(*log_, est, 0);
  const std::vector<std::string> header = headerOf(comparisonSamplesCsv(c));
  const std::vector<std::string> expected = {"t",
                                             "T1",
                                             "T2",
                                             "ax",
                                             "utilisation",
                                             "mu_max",
                                             "mu_hat_ekf",
                                             "mu_sigma_ekf",
                                             "mu_hat_ekf-paper",
                                             "mu_sigma_ekf-paper"};
  EXPECT_EQ(header, expected);
  const std::set<std::string> truth = {
      "vx",  "omega1_true", "omega2_true", "mu_max", "lambda_mux", "kappa1", "kappa2",
      "Fx1", "Fx2",         "Fz1",         "Fz2",    "mu1",        "mu2"};
  for (const std::string& h : header) {
    if (h.rfind("mu_hat_", 0) == 0 || h.rfind("mu_sigma_", 0) == 0) {
      EXPECT_EQ(truth.count(h), 0u) << h;
    }
  }
  // Without truth: no mu_max column, no metrics.
  MeasurementLog recorded = *log_;
  recorded.truth.clear();
  std::vector<LoadedEstimator> again = load({"ekf"});
  const Comparison r = compareEstimators(recorded, again, 0);
  EXPECT_FALSE(r.hasTruth());
  EXPECT_FALSE(r.estimators[0].metrics.has_value());
  EXPECT_EQ(headerOf(comparisonSamplesCsv(r)).size(), 7u);
}

TEST_F(CompareTest, TwoEstimatorsOfOneNameAreRefused) {
  std::vector<LoadedEstimator> est = load({"ekf", "ekf"});
  try {
    compareEstimators(*log_, est, 0);
    FAIL() << "two columns mu_hat_ekf accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "name");
    EXPECT_NE(std::string(e.what()).find("ekf.yaml"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_EQ(compareColumnName("ekf, tuned"), "ekf__tuned");
}

TEST_F(CompareTest, TheCliWritesTablesAndAFigureEqualToEstimate) {
  const CliResult r = runCli("compare '" + path("log.csv") + "' --estimators ekf,ekf-paper -o '" +
                             path("out") + "' --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  for (const char* f :
       {"estimates.csv", "metrics.csv", "steps.csv", "metrics.md", "estimates.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / f)) << f;
  }
  // gnuplot said nothing (a warning would be in its log).
  EXPECT_EQ(readTextFile(dir_ / "out" / "gnuplot.log"), "");
  EXPECT_NE(r.out.find("| ekf | ekf | 1/1 |"), std::string::npos) << r.out;
  // The estimates of `motomu estimate` with the same estimator, to the last digit.
  const CliResult single = runCli("estimate --log '" + path("log.csv") +
                                  "' --estimator ekf-paper -q --out '" + path("single.csv") + "'");
  ASSERT_EQ(single.exit_code, 0) << single.all();
  const std::vector<std::string> header = headerOf(readTextFile(dir_ / "out" / "estimates.csv"));
  const auto column = std::find(header.begin(), header.end(), "mu_hat_ekf-paper") - header.begin();
  ASSERT_LT(static_cast<std::size_t>(column), header.size());
  std::stringstream compared(readTextFile(dir_ / "out" / "estimates.csv"));
  std::stringstream estimated(readTextFile(path("single.csv")));
  std::string a, b;
  std::getline(compared, a);
  std::getline(estimated, b);
  int rows = 0;
  while (std::getline(compared, a) && std::getline(estimated, b)) {
    std::vector<std::string> fa, fb;
    std::stringstream sa(a), sb(b);
    for (std::string f; std::getline(sa, f, ',');) fa.push_back(f);
    for (std::string f; std::getline(sb, f, ',');) fb.push_back(f);
    ASSERT_EQ(fa[static_cast<std::size_t>(column)], fb[1]) << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(log_->samples.size()));
}

TEST_F(CompareTest, ARecordedLogGivesEstimatesWithoutMetrics) {
  const CliResult r =
      runCli("compare '" + path("recorded.csv") + "' -e ekf -o '" + path("recorded_out") + "' -q");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(r.all(), "");
  const std::string summary = readTextFile(dir_ / "recorded_out" / "metrics.csv");
  EXPECT_NE(summary.find("\nekf,ekf,,,,,,,,"), std::string::npos) << summary;
  EXPECT_EQ(readTextFile(dir_ / "recorded_out" / "gnuplot.log"), "");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "recorded_out" / "estimates.png"));
  // A vector figure for a paper.
  const CliResult svg = runCli("compare '" + path("recorded.csv") + "' -e ekf -o '" +
                               path("recorded_svg") + "' -q --figure-format svg");
  ASSERT_EQ(svg.exit_code, 0) << svg.all();
  EXPECT_NE(readTextFile(dir_ / "recorded_svg" / "estimates.svg").find("<svg"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "recorded_svg" / "estimates.png"));
  EXPECT_EQ(readTextFile(dir_ / "recorded_svg" / "gnuplot.log"), "");
  const CliResult bad = runCli("compare '" + path("recorded.csv") + "' -e ekf -o '" +
                               path("recorded_bad") + "' --figure-format jpeg");
  EXPECT_EQ(bad.exit_code, 2) << bad.all();
}

TEST_F(CompareTest, BadInputExits2NamingFileAndKey) {
  // No estimator named.
  CliResult r = runCli("compare '" + path("log.csv") + "' -o '" + path("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("--estimators/--config"), std::string::npos) << r.err;
  // An unknown shipped name: the shipped names listed.
  r = runCli("compare '" + path("log.csv") + "' -e ekf,nonesuch -o '" + path("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("nonesuch"), std::string::npos) << r.err;
  // An output that is the log: refused before anything is read.
  fs::create_directories(dir_ / "inplace");
  fs::copy_file(path("log.csv"), dir_ / "inplace" / "estimates.csv",
                fs::copy_options::overwrite_existing);
  r = runCli("compare '" + (dir_ / "inplace" / "estimates.csv").string() + "' -e ekf -o '" +
             (dir_ / "inplace").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("key '--out estimates.csv'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("LOG"), std::string::npos) << r.err;
  // A malformed log row: file and line named.
  {
    std::ofstream bad(path("bad_log.csv"));
    bad << "t,T1,T2,ax,omega1,omega2\n0,0,0,0,60,60\n0.001,0,zero,0,60,60\n";
  }
  r = runCli("compare '" + path("bad_log.csv") + "' -e ekf -o '" + path("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("bad_log.csv:3"), std::string::npos) << r.err;
  // A config with a bad key: file, line and key named.
  {
    std::ofstream bad(path("bad_config.yaml"));
    bad << "type: ekf\nname: broken\noptions:\n  q_mu: -1\n";
  }
  r = runCli("compare '" + path("log.csv") + "' -c '" + path("bad_config.yaml") + "' -o '" +
             path("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("bad_config.yaml:4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "estimates.csv"));
  // A fused estimator on a log without road-condition columns: refused as by estimate, not
  // run unfused.
  r = runCli("compare '" + path("log.csv") + "' -e ekf,ekf-fused -o '" + path("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("log.csv:1: key 'wet_class'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "estimates.csv"));
}

}  // namespace
}  // namespace motomu::harness
