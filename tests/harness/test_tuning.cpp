/// @file test_tuning.cpp
/// `motomu tune`: the objective on hand-made results, parameter resolution against the option
/// tables, the train/test split of a suite, and a small search end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"
#include "motomu/harness/tuning.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;
using test_support::runCli;
using test_support::testDir;

/// A run with one scenario (steps at 10 s: 1.0 -> 0.5 and 20 s: 0.5 -> 1.0, 30 s long),
/// one estimator, grid {0.4, 0.8}, reference 0.6 (appended, not part of the objective), 1 seed.
RunInfo twoStepInfo() {
  RunInfo info;
  info.suite_name = "hand";
  info.estimator_names = {"e"};
  info.estimator_types = {"ekf"};
  ScenarioInfo s;
  s.name = "s";
  s.duration_s = 30.0;
  s.step_times = {10.0, 20.0};
  s.step_lambda = {0.5, 1.0};
  info.scenarios = {s};
  info.excitations = {0.4, 0.8, 0.6};
  info.sweep_size = 2;
  info.reference_index = 2;
  info.seeds = 1;
  return info;
}

WindowMetrics window(int index, double before, double after, std::optional<double> delay,
                     double over) {
  WindowMetrics w;
  w.index = index;
  w.mu_before = before;
  w.mu_after = after;
  w.converged = delay.has_value();
  w.delay_s = delay;
  w.overestimate_s = over;
  return w;
}

TEST(Tuning, ObjectiveIsTheMeanRelativeDelayWithNotConvergedCostingOne) {
  const RunInfo info = twoStepInfo();
  std::vector<CaseResult> results(3);
  // Case 0 (e = 0.4): step 1 converged after 2 s of its 10 s window, step 2 not converged.
  results[0].id = 0;
  results[0].ok = true;
  results[0].metrics.windows = {window(0, 1, 1, 0.0, 0.0), window(1, 1.0, 0.5, 2.0, 3.0),
                                window(2, 0.5, 1.0, std::nullopt, 0.0)};
  // Case 1 (e = 0.8): failed -> both steps cost 1.
  results[1].id = 1;
  results[1].ok = false;
  // Case 2 (reference 0.6, off the grid): ignored however bad.
  results[2].id = 2;
  results[2].ok = false;
  const ObjectiveValue o = tuningObjective(info, results, 0, 0.0);
  EXPECT_EQ(o.steps, 4);
  EXPECT_EQ(o.converged, 1);
  EXPECT_EQ(o.failed_cases, 1);
  EXPECT_NEAR(o.delay_term, (0.2 + 1.0 + 1.0 + 1.0) / 4.0, 1e-12);
  EXPECT_NEAR(o.value, o.delay_term, 1e-12);
  // Safety: the downward step over-estimated 3 s of its 10 s window.
  const ObjectiveValue w = tuningObjective(info, results, 0, 2.0);
  EXPECT_EQ(w.downward_steps, 1);
  EXPECT_NEAR(w.safety_term, 0.3, 1e-12);
  EXPECT_NEAR(w.value, w.delay_term + 2.0 * 0.3, 1e-12);
  // A result id outside the run is a programming error.
  results[2].id = 7;
  EXPECT_THROW(tuningObjective(info, results, 0, 0.0), std::invalid_argument);
}

YAML::Node shippedConfig(const std::string& name) {
  return loadYamlFile(estimatorConfigPath(name));
}

TEST(Tuning, ParametersResolveAgainstTheOptionTable) {
  const YAML::Node cfg = shippedConfig("ekf");
  const auto p = resolveParameters("ekf", cfg, {"q_mu", "sigma_ax=0.01:0.5"}, "cli");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].key, "q_mu");
  EXPECT_TRUE(p[0].log_scale);
  EXPECT_NEAR(p[0].initial, 0.005, 1e-15);
  EXPECT_NEAR(p[0].lower, 0.0005, 1e-15);  // v0 / 10
  EXPECT_NEAR(p[0].upper, 0.05, 1e-15);    // 10 v0
  EXPECT_DOUBLE_EQ(p[1].lower, 0.01);
  EXPECT_DOUBLE_EQ(p[1].upper, 0.5);
  // Errors name the key.
  auto message = [&](const std::vector<std::string>& specs) -> std::string {
    try {
      resolveParameters("ekf", cfg, specs, "cli");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"no_such_key"}).find("not a numeric option"), std::string::npos);
  EXPECT_NE(message({"q_mu", "q_mu"}).find("twice"), std::string::npos);
  EXPECT_NE(message({"q_mu=0.1:0.01"}).find("empty search range"), std::string::npos);
  EXPECT_NE(message({"q_mu=-1:0.01"}).find("valid range"), std::string::npos);
  EXPECT_NE(message({"q_mu=abc"}).find("KEY=LO:HI"), std::string::npos);
  EXPECT_NE(message({"q_mu=0x1:2"}).find("decimal"), std::string::npos);
  EXPECT_NE(message({}).find("no parameters"), std::string::npos);
}

TEST(Tuning, ValuesAreWrittenIntoTheOptionsAndBuild) {
  const YAML::Node cfg = shippedConfig("mhe");
  const auto p = resolveParameters("mhe", cfg, {"q_mu", "ipopt.max_iter=10:80"}, "cli");
  ASSERT_TRUE(p[1].integer);
  const YAML::Node tuned = withParameters(cfg, p, {0.02, 41.6});
  EXPECT_DOUBLE_EQ(tuned["options"]["q_mu"].as<double>(), 0.02);
  EXPECT_EQ(tuned["options"]["ipopt"]["max_iter"].as<int>(), 42);
  EXPECT_DOUBLE_EQ(cfg["options"]["q_mu"].as<double>(), 0.01);  // the input is not changed
  EXPECT_NO_THROW(estimatorRegistry().build(ConfigMap(tuned, estimatorConfigPath("mhe"))));
}

TEST(Tuning, AWrappersParametersAreItsInlineInnerEstimatorsOptions) {
  const YAML::Node cfg = YAML::Load(
      "{type: aligned, name: al, alignment: {wheel_speed_age: 0.016}, inner: {type: ekf, "
      "options: {q_mu: 0.005, grade: {mode: estimate, q: 0.01}}}}");
  const auto p = resolveParameters("aligned", cfg, {"q_mu", "grade.q"}, "cli");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].initial, 0.005);
  EXPECT_DOUBLE_EQ(p[1].initial, 0.01);
  const YAML::Node tuned = withParameters(cfg, p, {0.007, 0.02});
  EXPECT_DOUBLE_EQ(tuned["inner"]["options"]["q_mu"].as<double>(), 0.007);
  EXPECT_DOUBLE_EQ(tuned["inner"]["options"]["grade"]["q"].as<double>(), 0.02);
  EXPECT_FALSE(tuned["options"]);
  EXPECT_DOUBLE_EQ(cfg["inner"]["options"]["q_mu"].as<double>(), 0.005);  // input unchanged
  EXPECT_NO_THROW(estimatorRegistry().build(ConfigMap(tuned, "<test>")));
  // An option the inner type does not have.
  EXPECT_THROW(resolveParameters("aligned", cfg, {"ipopt.tol"}, "cli"), InputError);
}

/// A suite file with two training and one test scenario (written into a temporary dir).
std::string writeSplitSuite(const fs::path& dir, const std::string& extra) {
  fs::create_directories(dir);
  const std::string scen = std::string(MOTOMU_DATA_DIR) + "/benchmarks/scenarios/";
  std::ofstream out(dir / "split.yaml");
  out << "name: split\n"
      << "scenarios:\n"
      << "  - {file: " << scen << "paper_sawtooth.yaml, role: train}\n"
      << "  - {file: " << scen << "paper_sawtooth_touring.yaml, role: test}\n"
      << "  - " << scen << "wet_braking.yaml\n"
      << "estimators: [ekf-paper, ekf]\n"
      << "duration_s: 26.0\n"
      << "sweep: [0.8]\n"
      << "seeds: 2\n"
      << extra;
  return (dir / "split.yaml").string();
}

TEST(Tuning, SuitePartsKeepTrainingAndTestApart) {
  const fs::path dir = testDir();
  const Suite s = Suite::fromFile(writeSplitSuite(dir, "holdout_seeds: 3\n"));
  ASSERT_EQ(s.scenario_roles.size(), 3u);
  EXPECT_EQ(s.scenario_roles[2], ScenarioRole::kBoth);
  const Suite train = s.part(SuitePart::kTrain);
  ASSERT_EQ(train.scenarios.size(), 2u);  // the train one and the role-both one
  EXPECT_EQ(train.seeds, 2);
  EXPECT_EQ(train.seed_offset, 0);
  const Suite test = s.part(SuitePart::kTest);
  ASSERT_EQ(test.scenarios.size(), 2u);  // the test one and the role-both one
  EXPECT_EQ(test.seeds, 3);
  EXPECT_EQ(test.seed_offset, 2);  // seeds k = 2, 3, 4: never a training seed
  EXPECT_EQ(s.part(SuitePart::kAll).scenarios.size(), 3u);
  // Without held-out seeds a role-both scenario is training data only: the test part is the
  // role-test scenario with the training seed numbers.
  const Suite s0 = Suite::fromFile(writeSplitSuite(dir, ""));
  const Suite test0 = s0.part(SuitePart::kTest);
  ASSERT_EQ(test0.scenarios.size(), 1u);
  EXPECT_EQ(test0.seed_offset, 0);
  // A suite without test scenarios and without held-out seeds has no test part.
  Suite plain = s0;
  plain.scenario_roles.assign(plain.scenarios.size(), ScenarioRole::kBoth);
  EXPECT_THROW(plain.part(SuitePart::kTest), InputError);
}

TEST(Tuning, BadTuningBlocksNameTheKey) {
  const fs::path dir = testDir();
  auto message = [&](const std::string& extra) -> std::string {
    try {
      Suite::fromFile(writeSplitSuite(dir, extra));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("tuning: {params: {nobody: [q_mu]}}\n").find("tuning.params.nobody"),
            std::string::npos);
  EXPECT_NE(message("tuning: {algorithm: annealing}\n").find("tuning.algorithm"),
            std::string::npos);
  EXPECT_NE(message("tuning: {evaluations: 0}\n").find("tuning.evaluations"), std::string::npos);
  EXPECT_NE(message("tuning: {params: {ekf: []}}\n").find("tuning.params.ekf"), std::string::npos);
  EXPECT_NE(message("scenarios_extra: 1\n").find("scenarios_extra"), std::string::npos);
}

TEST(Tuning, TruthsSimulatedAheadGiveTheSameCasesAsTheRunner) {
  Suite s = Suite::fromFile(std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/smoke.yaml");
  s.duration_s = 13.0;
  SuiteRunner plain(s), ahead(s);
  ahead.precomputeTruths();
  const std::vector<CaseSpec> cases = enumerateCases(plain.info());
  for (const auto& c : cases) {
    const CaseResult a = plain.runTask({c}).front();
    const CaseResult b = ahead.runTask({c}).front();
    ASSERT_EQ(a.ok, b.ok) << c.id;
    ASSERT_EQ(a.metrics.windows.size(), b.metrics.windows.size());
    for (std::size_t w = 0; w < a.metrics.windows.size(); ++w) {
      EXPECT_EQ(a.metrics.windows[w].delay_s, b.metrics.windows[w].delay_s) << c.id;
      EXPECT_EQ(a.metrics.windows[w].overestimate_s, b.metrics.windows[w].overestimate_s);
    }
    EXPECT_EQ(a.metrics.rmse, b.metrics.rmse) << c.id;
  }
}

TEST(Tuning, SearchImprovesTheTrainingObjectiveAndScoresTheHeldOutPart) {
  const fs::path dir = testDir();
  const Suite s = Suite::fromFile(writeSplitSuite(dir, "holdout_seeds: 1\n"));
  TuningOptions opt;
  opt.estimator = "ekf";
  // A deliberately poor start (q_mu 100x too small: the estimate barely moves), searched up.
  opt.params = {"q_mu=0.00005:0.05"};
  opt.evaluations = 6;
  opt.jobs = 1;
  Suite slow = s;
  slow.estimators[1].config["options"]["q_mu"] = 0.00005;
  int progress_calls = 0;
  opt.progress = [&](const TuningEvaluation&) { ++progress_calls; };
  const TuningResult r = tuneEstimator(slow, opt);
  EXPECT_EQ(static_cast<int>(r.history.size()), progress_calls);
  EXPECT_LE(r.history.size(), 6u);
  EXPECT_GT(r.train_cases, 0);
  EXPECT_GT(r.test_cases, 0);
  EXPECT_LT(r.train_tuned.value, r.train_default.value);
  EXPECT_GT(r.tuned[0], 0.00005);
  // Deterministic: the same inputs give the same search.
  const TuningResult again = tuneEstimator(slow, opt);
  EXPECT_EQ(again.tuned, r.tuned);
  EXPECT_EQ(again.test_tuned.value, r.test_tuned.value);
  // The report follows the contract.
  const nlohmann::json j = tuningReportJson(r);
  EXPECT_EQ(j["estimator"], "ekf");
  EXPECT_TRUE(j["params"].contains("q_mu"));
  EXPECT_TRUE(j["objective"]["test"]["tuned"].is_number());
  EXPECT_TRUE(j["objective"]["train"]["default"].is_number());
}

TEST(Tuning, CliWritesAConfigThatEstimateAccepts) {
  const fs::path dir = testDir();
  const std::string suite = writeSplitSuite(dir, "holdout_seeds: 1\n");
  const std::string out = (dir / "tuned.yaml").string();
  const std::string report = (dir / "tune.json").string();
  const auto r = runCli("tune '" + suite +
                        "' --estimator ekf-paper --params q_mu --evaluations 2 "
                        "--jobs 1 --out '" +
                        out + "' --report '" + report + "'");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_TRUE(fs::exists(report));
  const YAML::Node tuned = loadYamlFile(out);
  EXPECT_EQ(tuned["type"].as<std::string>(), "ekf-paper");
  EXPECT_NO_THROW(estimatorRegistry().build(ConfigMap(tuned, out)));
  // Bad input exits 2 naming the key.
  const auto bad = runCli("tune '" + suite +
                          "' --estimator ekf --params nonsense --evaluations 2 "
                          "--out '" +
                          out + "'");
  EXPECT_EQ(bad.exit_code, 2);
  // A --params error is the command line's, not the suite file's.
  EXPECT_NE(bad.err.find("command line: key '--params nonsense'"), std::string::npos) << bad.err;
  const auto nobody =
      runCli("tune '" + suite + "' --estimator nobody --params q_mu --out '" + out + "'");
  EXPECT_EQ(nobody.exit_code, 2);
  EXPECT_NE(nobody.err.find("key '--estimator': no estimator named 'nobody' in the suite"),
            std::string::npos)
      << nobody.err;
  for (const char* w : {"nan", "-1", "inf"}) {
    const auto weight =
        runCli("tune '" + suite + "' --estimator ekf --params q_mu --safety-weight " + w +
               " --out '" + out + "'");
    EXPECT_EQ(weight.exit_code, 2) << w;
    EXPECT_NE(weight.err.find("--safety-weight"), std::string::npos) << weight.err;
  }
}

}  // namespace
}  // namespace motomu::harness
