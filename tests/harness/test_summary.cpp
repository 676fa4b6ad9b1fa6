/// @file test_summary.cpp
/// Aggregation into the summary, the exporters and their round trips, on hand-made results.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/results.hpp"
#include "motomu/harness/summary.hpp"
#include "temp_files.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

RunInfo makeInfo() {
  RunInfo info;
  info.suite_name = "hand";
  info.suite_file = "hand.yaml";
  info.estimator_names = {"fast", "slow"};
  info.estimator_types = {"ekf", "mhe"};
  ScenarioInfo s;
  s.file = "s.yaml";
  s.name = "s";
  s.base_seed = 7;
  s.duration_s = 30;
  s.step_times = {10.0, 20.0};
  s.step_lambda = {0.5, 1.0};
  s.initial_lambda = 1.0;
  info.scenarios = {s};
  info.excitations = {0.4, 0.8};
  info.sweep_size = 2;
  info.reference_index = 1;
  info.seeds = 2;
  TyreCurve c;
  c.tyre = "rear";
  c.fz = 1500;
  c.kappa = {-0.1, 0.0, 0.1};
  c.mu = {-1.0, 0.0, 1.0};
  info.tyre_curves = {c};
  return info;
}

/// A 10 Hz trace over 30 s; the estimate follows the truth after `lag` seconds (never if < 0).
CaseResult makeResult(const CaseSpec& c, const std::string& name, double lag) {
  std::vector<double> t, mu, hat;
  for (int i = 0; i <= 300; ++i) {
    const double ti = i * 0.1;
    t.push_back(ti);
    const double m = ti < 10 ? 1.0 : ti < 20 ? 0.5 : 1.0;
    mu.push_back(m);
    const double prev = ti < 10 ? 1.0 : ti < 20 ? 1.0 : 0.5;
    const double since = ti < 10 ? 1e9 : ti < 20 ? ti - 10 : ti - 20;
    hat.push_back(lag >= 0 && since >= lag ? m : prev);
  }
  CaseResult r;
  r.id = c.id;
  r.estimator = name;
  r.ok = true;
  r.metrics = computeRunMetrics(t, mu, hat, {10.0, 20.0}, {0.10, 1.0});
  r.simulated_s = 30;
  r.compute_s = 0.03 * (c.estimator + 1);
  for (int i = 0; i < 301; ++i) r.update_us.add(10.0 * (c.estimator + 1) + i % 7);
  r.iterations.add(c.estimator == 1 ? 4 : 0);
  r.statuses["ok"] = 301;
  r.achieved_excitation = {c.excitation, c.excitation + 0.01};
  if (c.trace) {
    for (std::size_t i = 0; i < t.size(); i += 10) {
      r.trace.push_back({t[i], mu[i], hat[i], 0.01, 0.3, -0.3, -100, 200, mu[i], c.excitation});
    }
  }
  return r;
}

std::vector<CaseResult> makeResults(const RunInfo& info) {
  std::vector<CaseResult> out;
  for (const CaseSpec& c : enumerateCases(info)) {
    const std::string& name = info.estimator_names[c.estimator];
    double lag = c.estimator == 0 ? 1.5 + c.seed_index : 3.0;
    if (c.estimator == 1 && c.excitation_index == 0) lag = -1;  // slow fails at 0.4
    CaseResult r = makeResult(c, name, lag);
    if (c.estimator == 1 && c.excitation_index == 1 && c.seed_index == 1) {
      r = CaseResult();  // a failed case keeps only its message
      r.id = c.id;
      r.estimator = name;
      r.ok = false;
      r.message = "simulation: wheelie at t = 12 s";
    }
    out.push_back(r);
  }
  return out;
}

/// The results with information delays per group: at e = 0.8 step 1 2.0 s, step 2 1.0 s; at
/// e = 0.4 step 1 4.0 s, step 2 none.
std::vector<CaseResult> withInformation(const RunInfo& info, std::vector<CaseResult> results) {
  for (const CaseSpec& c : enumerateCases(info)) {
    for (WindowMetrics& w : results[c.id].metrics.windows) {
      if (w.index == 1) w.info_delay_s = c.excitation_index == 1 ? 2.0 : 4.0;
      if (w.index == 2 && c.excitation_index == 1) w.info_delay_s = 1.0;
    }
  }
  return results;
}

TEST(Summary, InformationDelayThresholdAndBoundCheck) {
  const RunInfo info = makeInfo();
  const json s = buildSummary(info, withInformation(info, makeResults(info)), 1.0, 1);
  const json& bound = s["information"];
  // Per step at the reference excitation, over the groups (seeds).
  ASSERT_EQ(bound["steps"].size(), 2u);
  EXPECT_EQ(bound["steps"][0]["runs"], 2);
  EXPECT_EQ(bound["steps"][0]["info_delay_runs"], 2);
  EXPECT_DOUBLE_EQ(bound["steps"][0]["info_delay_s"]["median"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(bound["steps"][1]["info_delay_s"]["max"].get<double>(), 1.0);
  // Sweep: at 0.4 half the steps have a delay, at 0.8 all: threshold 0.8.
  EXPECT_EQ(bound["sweep"][0]["steps"], 4);
  EXPECT_EQ(bound["sweep"][0]["info_delay_steps"], 2);
  EXPECT_DOUBLE_EQ(bound["sweep"][1]["info_delay_fraction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(bound["information_threshold"].get<double>(), 0.8);
  // Bound check of "fast" (delays 1.5 s and 2.5 s by seed): below the bound at e = 0.8 step 1
  // seed 0 (1.5 < 2.0), at e = 0.4 step 1 both seeds (< 4.0) and step 2 both (no delay).
  const json& fast = s["estimators"]["fast"]["information"];
  EXPECT_EQ(fast["converged_steps"], 8);
  EXPECT_EQ(fast["below_bound"], 5);
  EXPECT_EQ(fast["below_bound_at_step"], 0);
  EXPECT_DOUBLE_EQ(fast["below_bound_fraction"].get<double>(), 5.0 / 8.0);
  // Median delay 2.0 over median information delay 1.5 at the reference excitation.
  EXPECT_DOUBLE_EQ(fast["delay_ratio"].get<double>(), 2.0 / 1.5);
  EXPECT_DOUBLE_EQ(s["estimators"]["fast"]["steps"][0]["info_delay_s"]["median"].get<double>(),
                   2.0);
  // In the tables.
  const std::string md = comparisonMarkdown(s);
  EXPECT_NE(md.find("information threshold 0.80"), std::string::npos) << md;
  EXPECT_NE(md.find("2.000 (2.000), 2/2 |"), std::string::npos) << md;
  EXPECT_NE(stepsCsv(s).find("info_delay_median_s"), std::string::npos);
  EXPECT_NE(comparisonCsv(s).find("information_threshold,delay_ratio,below_bound_fraction"),
            std::string::npos);
}

TEST(Summary, OverEstimationTimeAfterDownwardSteps) {
  const RunInfo info = makeInfo();
  const json s = buildSummary(info, makeResults(info), 1.0, 1);
  const json& fast = s["estimators"]["fast"];
  const json& slow = s["estimators"]["slow"];
  // Step 1 (1.0 -> 0.5): the estimate stays at 1.0 > 1.1 * 0.5 for the lag (1.5 s, 2.5 s).
  EXPECT_NEAR(fast["steps"][0]["overestimate_s"]["median"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(fast["steps"][0]["overestimate_s"]["max"].get<double>(), 2.5, 1e-9);
  // Step 2 (0.5 -> 1.0) under-estimates: conservative, no over-estimation time.
  EXPECT_DOUBLE_EQ(fast["steps"][1]["overestimate_s"]["max"].get<double>(), 0.0);
  // Over all downward steps at the reference excitation (one per seed).
  EXPECT_EQ(fast["overestimate_s"]["downward_steps"], 2);
  EXPECT_NEAR(fast["overestimate_s"]["median"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(fast["overestimate_s"]["mean"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(fast["overestimate_s"]["max"].get<double>(), 2.5, 1e-9);
  // The failed case has no trace: only the other seed counts.
  EXPECT_EQ(slow["overestimate_s"]["downward_steps"], 1);
  EXPECT_NEAR(slow["overestimate_s"]["max"].get<double>(), 3.0, 1e-9);
  // Sweep at 0.4: slow never follows, over-estimating for the whole 10 s window.
  EXPECT_NEAR(slow["sweep"][0]["overestimate_median_s"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(fast["sweep"][0]["overestimate_max_s"].get<double>(), 2.5, 1e-9);
  // In the tables.
  const std::string md = comparisonMarkdown(s);
  EXPECT_NE(md.find("over-estimation median / max [s]"), std::string::npos);
  EXPECT_NE(md.find("| 1 | 10 | 1.00 → 0.50 | 2.00 (2.50) | 3.00 (3.00) |"), std::string::npos)
      << md;
  EXPECT_EQ(md.find("| 2 | 20 | 0.50 → 1.00 | 0.00"), std::string::npos) << "upward step listed";
  EXPECT_NE(comparisonCsv(s).find("overestimate_median_s"), std::string::npos);
}

TEST(Cases, EnumerationOrderAndShards) {
  const RunInfo info = makeInfo();
  const auto cases = enumerateCases(info);
  ASSERT_EQ(cases.size(), 8u);
  EXPECT_EQ(info.caseCount(), 8);
  // Estimator varies fastest, then seed, then excitation.
  EXPECT_EQ(cases[1].estimator, 1);
  EXPECT_EQ(cases[2].seed_index, 1);
  EXPECT_EQ(cases[2].seed, 8);  // base_seed + k
  EXPECT_EQ(cases[4].excitation_index, 1);
  EXPECT_EQ(cases[5].group, 2);
  int traces = 0;
  for (const auto& c : cases) traces += c.trace ? 1 : 0;
  EXPECT_EQ(traces, 2);  // seed 0 at the reference excitation, every estimator
  EXPECT_TRUE(cases[4].trace);
  // Every case in exactly one shard; the cases of one simulation stay together.
  for (int n : {1, 2, 3, 5}) {
    for (const auto& c : cases) {
      int hits = 0;
      for (int k = 1; k <= n; ++k) hits += inShard(c, k, n) ? 1 : 0;
      EXPECT_EQ(hits, 1);
      EXPECT_EQ(inShard(c, 1, n), inShard(cases[c.group * 2], 1, n));
    }
  }
}

TEST(Summary, AggregatesPerTheRules) {
  const RunInfo info = makeInfo();
  const json s = buildSummary(info, makeResults(info), 1.0, 1);
  const json& fast = s["estimators"]["fast"];
  const json& slow = s["estimators"]["slow"];
  EXPECT_EQ(s["estimators"].begin().key(), "fast");  // suite order kept
  EXPECT_EQ(fast["type"], "ekf");
  EXPECT_DOUBLE_EQ(fast["reference_excitation"].get<double>(), 0.8);
  ASSERT_EQ(fast["steps"].size(), 2u);
  const json& st = fast["steps"][0];
  EXPECT_DOUBLE_EQ(st["t"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(st["mu_before"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(st["mu_after"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(st["lambda_before"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(st["lambda_after"].get<double>(), 0.5);
  // Delays 1.5 s (seed 0) and 2.5 s (seed 1).
  EXPECT_NEAR(st["delay_s"]["median"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(st["delay_s"]["max"].get<double>(), 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(st["converged_fraction"].get<double>(), 1.0);
  EXPECT_NEAR(fast["delay_s"]["median"].get<double>(), 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(fast["converged_fraction"].get<double>(), 1.0);
  ASSERT_EQ(fast["initial"].size(), 1u);
  EXPECT_EQ(fast["initial"][0]["index"], 0);
  EXPECT_TRUE(fast["excitation_threshold"].is_number());
  EXPECT_DOUBLE_EQ(fast["excitation_threshold"].get<double>(), 0.4);
  EXPECT_EQ(fast["failed_cases"].size(), 0u);
  EXPECT_EQ(fast["iterations"]["max"], 0);
  // The failed case counts as a run that did not converge.
  EXPECT_EQ(slow["failed_cases"].size(), 1u);
  EXPECT_EQ(slow["failed_cases"][0]["message"], "simulation: wheelie at t = 12 s");
  EXPECT_EQ(slow["failed_cases"][0]["seed"], 8);
  EXPECT_DOUBLE_EQ(slow["steps"][0]["converged_fraction"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(slow["converged_fraction"].get<double>(), 0.5);
  EXPECT_NEAR(slow["delay_s"]["median"].get<double>(), 3.0, 1e-9);
  // Sweep: 0 % at 0.4, 50 % at 0.8 -> no threshold.
  ASSERT_EQ(slow["sweep"].size(), 2u);
  EXPECT_DOUBLE_EQ(slow["sweep"][0]["converged_fraction"].get<double>(), 0.0);
  EXPECT_TRUE(slow["sweep"][0]["delay_median_s"].is_null());
  EXPECT_EQ(slow["sweep"][1]["steps"], 4);
  EXPECT_EQ(slow["sweep"][1]["converged"], 2);
  EXPECT_TRUE(slow["excitation_threshold"].is_null());
  EXPECT_EQ(slow["iterations"]["median"], 4);
  EXPECT_EQ(s["cases"]["failed"], 1);
  EXPECT_EQ(s["cases"]["total"], 8);
  EXPECT_DOUBLE_EQ(slow["real_time_factor"].get<double>(), 30.0 / 0.06);
  // RMSE: median over the runs (the failed one excluded).
  EXPECT_TRUE(fast["rmse"].is_number());
}

TEST(Summary, AStepAtTheEndOfTheRunIsNoStep) {
  // A third step at the last sample (30 s): its one-sample window is shorter than
  // kMinWindowS, so no run scores it and the summary counts two steps, not a third one that
  // never converged.
  RunInfo info = makeInfo();
  info.scenarios[0].step_times = {10.0, 20.0, 30.0};
  info.scenarios[0].step_lambda = {0.5, 1.0, 0.4};
  EXPECT_EQ(info.scenarios[0].scoredSteps(), 2);
  std::vector<CaseResult> results;
  for (const CaseSpec& c : enumerateCases(info)) {
    CaseResult r = makeResult(c, info.estimator_names[c.estimator], 1.0);
    std::vector<double> t, mu, hat;
    for (int i = 0; i <= 300; ++i) {
      const double ti = i * 0.1;
      t.push_back(ti);
      const double m = ti < 10 ? 1.0 : ti < 20 ? 0.5 : ti < 30 - 1e-9 ? 1.0 : 0.4;
      mu.push_back(m);
      hat.push_back(ti < 10 || (ti >= 11 && ti < 20) ? std::min(m, 1.0) : ti >= 21 ? 1.0 : 0.7);
    }
    r.metrics = computeRunMetrics(t, mu, hat, info.scenarios[0].step_times, {0.10, 1.0});
    results.push_back(r);
  }
  const json s = buildSummary(info, results, 1.0, 1);
  const json& fast = s["estimators"]["fast"];
  ASSERT_EQ(fast["steps"].size(), 2u);
  EXPECT_DOUBLE_EQ(fast["steps"][1]["t"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(fast["converged_fraction"].get<double>(), 1.0);
  EXPECT_EQ(fast["runs"], 4);  // 2 seeds x 2 steps at the reference
  EXPECT_EQ(fast["sweep"][1]["steps"], 4);
  EXPECT_EQ(fast["sweep"][1]["converged"], 4);
  EXPECT_EQ(s["information"]["steps"].size(), 2u);
  EXPECT_EQ(s["information"]["sweep"][1]["steps"], 4);
}

TEST(Summary, ResultOrderDoesNotMatterAndGapsAreErrors) {
  const RunInfo info = makeInfo();
  std::vector<CaseResult> results = makeResults(info);
  const json a = buildSummary(info, results, 1.0, 1);
  std::reverse(results.begin(), results.end());
  const json b = buildSummary(info, results, 2.0, 2);
  EXPECT_NE(a, b);                            // timing differs ...
  EXPECT_EQ(stripTiming(a), stripTiming(b));  // ... nothing else
  EXPECT_FALSE(stripTiming(a)["estimators"]["fast"].contains("update_us"));
  results.pop_back();
  EXPECT_THROW(buildSummary(info, results, 0, 1), std::invalid_argument);
  results.push_back(results.front());
  EXPECT_THROW(buildSummary(info, results, 0, 1), std::invalid_argument);
}

TEST(Exporters, AFailedReportLeavesNoComparisonWithoutSummary) {
  const RunInfo info = makeInfo();
  const std::vector<CaseResult> results = makeResults(info);
  const json s = buildSummary(info, results, 1.0, 1);
  const fs::path dir = test_support::testDir() / "report";
  // The last file of the report (summary.json) fails as on a full disk: none of the report's
  // files may appear, and the error names the reason.
  motomu::testing::setOutputWriteFailure(ENOSPC, "summary.json");
  std::string message;
  try {
    writeReport(dir.string(), info, results, s, /*figures=*/false);
  } catch (const InputError& e) {
    message = e.what();
  }
  motomu::testing::setOutputWriteFailure(0);
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  EXPECT_NE(message.find("summary.json"), std::string::npos) << message;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    // Only the traces (the figures' data, written before the report) may be there: no
    // comparison.*, no summary.json, no temporary.
    if (e.is_directory()) continue;
    EXPECT_EQ(e.path().parent_path().filename(), "traces") << e.path();
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  writeReport(dir.string(), info, results, s, /*figures=*/false);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "comparison.md"));
}

TEST(Exporters, SummaryRoundTripAndTables) {
  const RunInfo info = makeInfo();
  const std::vector<CaseResult> results = makeResults(info);
  const json s = buildSummary(info, results, 1.0, 1);
  const fs::path dir = test_support::testDir() / "report";
  writeReport(dir.string(), info, results, s, /*figures=*/false);
  const json back = readSummaryJson((dir / "summary.json").string());
  EXPECT_EQ(back, s);
  EXPECT_DOUBLE_EQ(back["estimators"]["fast"]["steps"][0]["delay_s"]["median"].get<double>(),
                   s["estimators"]["fast"]["steps"][0]["delay_s"]["median"].get<double>());
  EXPECT_EQ(comparisonMarkdown(back), comparisonMarkdown(s));
  EXPECT_EQ(comparisonCsv(back), comparisonCsv(s));
  EXPECT_EQ(comparisonLatex(back), comparisonLatex(s));

  const std::string csv = comparisonCsv(s);
  std::istringstream lines(csv);
  std::string header, row1, row2, extra;
  std::getline(lines, header);
  std::getline(lines, row1);
  std::getline(lines, row2);
  EXPECT_FALSE(std::getline(lines, extra));
  EXPECT_EQ(header.rfind("estimator,type,reference_excitation,excitation_threshold,", 0), 0u);
  EXPECT_EQ(row1.rfind("fast,ekf,0.8,0.4,2,", 0), 0u) << row1;
  EXPECT_EQ(row2.rfind("slow,mhe,0.8,,3,", 0), 0u) << row2;
  const std::string md = comparisonMarkdown(s);
  EXPECT_NE(md.find("| fast | ekf | 0.40 | 2.00 | 2.50 | 100 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| slow | mhe | none | 3.00 | 3.00 | 50 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 10 | 1.00 → 0.50 | 2.00 (2.50), 100 % | 3.00 (3.00), 50 % |"),
            std::string::npos)
      << md;
  const std::string tex = comparisonLatex(s);
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.find("slow & mhe & -- & 3.00 & 3.00 & 50 \\% &"), std::string::npos) << tex;
  // Delays of both estimators, then the information delay with the tyre known and unknown.
  EXPECT_NE(tex.find("1 & 10 & $1.00 \\to 0.50$ & 2.00 (2.50) & 3.00 (3.00) & -- (--) & -- (--) "
                     "\\\\"),
            std::string::npos)
      << tex;
  for (const char* f : {"comparison.csv", "comparison.md", "comparison.tex", "comparison_steps.csv",
                        "comparison_sweep.csv", "traces/fast.csv", "traces/slow.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  std::ifstream trace(dir / "traces" / "fast.csv");
  std::string th;
  std::getline(trace, th);
  EXPECT_EQ(th,
            "t,mu_max,mu_hat,mu_sigma,mu1,mu2,T1,T2,lambda_mux,excitation,k1,k2,k1_sigma,k2_sigma,"
            "lkx1,lkx2");
  int rows = 0;
  for (std::string l; std::getline(trace, l);) ++rows;
  EXPECT_EQ(rows, 31);
}

TEST(Exporters, FiguresAreRenderedWithGnuplot) {
  const RunInfo info = makeInfo();
  const std::vector<CaseResult> results = makeResults(info);
  const json s = buildSummary(info, results, 1.0, 1);
  const fs::path dir = test_support::testDir() / "report";
  const std::vector<std::string> warnings = writeReport(dir.string(), info, results, s, true);
  for (const auto& w : warnings) ADD_FAILURE() << w;
  for (const char* f : {"tyre_curves.png", "estimates.png", "delays.png", "sweep.png"}) {
    ASSERT_TRUE(fs::exists(dir / "figures" / f)) << f;
    EXPECT_GT(fs::file_size(dir / "figures" / f), 1000u) << f;
  }
  // gnuplot drew every figure without a warning (an empty panel, a bad column, ...).
  std::ifstream log(dir / "figures" / "gnuplot.log");
  for (std::string line; std::getline(log, line);) ADD_FAILURE() << "gnuplot: " << line;
  // No estimator estimates k: estimates.png is the mu panel alone (600 px high, not 850).
  const auto pngHeight = [](const fs::path& png) {
    std::ifstream in(png, std::ios::binary);
    unsigned char b[24] = {};
    in.read(reinterpret_cast<char*>(b), 24);
    return (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
  };
  EXPECT_EQ(pngHeight(dir / "figures" / "estimates.png"), 600);
  // With a k estimate in a trace the stiffness panel is drawn, again without a warning.
  std::vector<CaseResult> with_k = results;
  for (auto& r : with_k) {
    for (auto& row : r.trace) {
      row.k1 = row.k2 = 1.0;
      row.k1_sigma = row.k2_sigma = 0.01;
      row.lkx1 = row.lkx2 = 1.0;
    }
  }
  const std::vector<std::string> warnings_k = writeReport(dir.string(), info, with_k, s, true);
  for (const auto& w : warnings_k) ADD_FAILURE() << w;
  EXPECT_EQ(pngHeight(dir / "figures" / "estimates.png"), 850);
  std::ifstream log_k(dir / "figures" / "gnuplot.log");
  for (std::string line; std::getline(log_k, line);) ADD_FAILURE() << "gnuplot: " << line;
  // Vector formats for papers: the same figures as SVG and PDF, again without a warning.
  for (const std::string format : {"svg", "pdf"}) {
    const std::vector<std::string> w = writeReport(dir.string(), info, with_k, s, true, format);
    for (const auto& x : w) ADD_FAILURE() << format << ": " << x;
    for (const char* name : {"tyre_curves", "estimates", "delays", "sweep"}) {
      const fs::path file = dir / "figures" / (std::string(name) + "." + format);
      ASSERT_TRUE(fs::exists(file)) << file;
      const std::string head = test_support::readTextFile(file).substr(0, 200);
      EXPECT_NE(head.find(format == "svg" ? "<svg" : "%PDF"), std::string::npos) << file;
    }
    std::ifstream log_f(dir / "figures" / "gnuplot.log");
    for (std::string line; std::getline(log_f, line);) ADD_FAILURE() << format << ": " << line;
  }
  EXPECT_THROW(writeReport(dir.string(), info, with_k, s, true, "jpeg"), InputError);
  std::ifstream delays(dir / "figures" / "data" / "delays.dat");
  std::string header, row;
  std::getline(delays, header);
  std::getline(delays, row);
  EXPECT_EQ(header,
            "step \"fast\" \"fast min\" \"fast max\" \"slow\" \"slow min\" \"slow max\" "
            "\"information delay\" \"information delay, tyre unknown\"");
  // Median, min, max over the converged seeds per estimator (fast: 1.5 and 2.5 s; slow: one
  // seed, 3 s); no information delays in these results.
  EXPECT_EQ(row, "\"10s:1.0→0.5\" 2 1.5 2.5 3 3 3 ? ?");
}

TEST(Exporters, CaseResultAndShardFileRoundTrip) {
  const RunInfo info = makeInfo();
  const std::vector<CaseResult> results = makeResults(info);
  for (const auto& r : results) {
    const nlohmann::json j = toJson(r);
    const CaseResult back = caseResultFromJson(nlohmann::json::parse(j.dump()));
    EXPECT_EQ(toJson(back), j);
  }
  const fs::path path = test_support::tempPath("shard.jsonl");
  writeShardFile(path.string(), info, 1, 1, {0, 1, 2, 3, 4, 5, 6, 7}, results, 3.5);
  const ShardFile f = readShardFile(path.string());
  EXPECT_EQ(f.info.toJson(), info.toJson());
  EXPECT_EQ(f.case_ids.size(), 8u);
  EXPECT_DOUBLE_EQ(f.wall_time_s, 3.5);
  ASSERT_EQ(f.results.size(), results.size());
  EXPECT_EQ(stripTiming(buildSummary(f.info, f.results, 0, 1)),
            stripTiming(buildSummary(info, results, 0, 1)));
}

}  // namespace
}  // namespace motomu::harness
