/// @file test_runner.cpp
/// Worker processes, determinism across job counts, shards + merge, failure reporting.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/metrics.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/summary.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "temp_files.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::vector<CaseSpec> fakeCases(int n) {
  std::vector<CaseSpec> cases(n);
  for (int i = 0; i < n; ++i) {
    cases[i].id = i;
    cases[i].group = i / 2;
  }
  return cases;
}

/// A deterministic fake case: its numbers depend on the id only. Case 7 kills its worker,
/// case 9 throws.
std::vector<CaseResult> fakeTask(const std::vector<CaseSpec>& specs) {
  std::vector<CaseResult> out;
  for (const auto& c : specs) {
    if (c.id == 7) raise(SIGKILL);
    if (c.id == 9) throw std::runtime_error("boom");
    CaseResult r;
    r.id = c.id;
    r.estimator = "fake";
    r.ok = true;
    r.metrics.rmse = 1.0 / (c.id + 3);
    r.metrics.steps = c.id;
    out.push_back(r);
  }
  return out;
}

std::string dumpAll(const std::vector<CaseResult>& results) {
  std::string s;
  for (const auto& r : results) s += toJson(r).dump() + "\n";
  return s;
}

TEST(Workers, SameResultsForAnyJobCountAndFailuresReported) {
  const auto cases = fakeCases(12);
  std::vector<Task> tasks;
  for (int g = 0; g < 6; ++g) tasks.push_back({{2 * g, 2 * g + 1}, static_cast<double>(g % 3)});
  const auto one = runTasks(cases, tasks, fakeTask, 1);
  ASSERT_EQ(one.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(one[i].id, i);
  // Case 7 killed its worker: both cases of that task fail with the signal, the rest go on.
  EXPECT_FALSE(one[6].ok);
  EXPECT_FALSE(one[7].ok);
  EXPECT_NE(one[7].message.find("worker process died: signal 9"), std::string::npos)
      << one[7].message;
  EXPECT_FALSE(one[9].ok);
  EXPECT_EQ(one[9].message, "task failed: boom");
  EXPECT_TRUE(one[11].ok);
  EXPECT_DOUBLE_EQ(*one[11].metrics.rmse, 1.0 / 14);
  int progress_calls = 0, last_done = 0;
  const auto two = runTasks(cases, tasks, fakeTask, 2, [&](int done, int total) {
    ++progress_calls;
    EXPECT_EQ(total, 12);
    EXPECT_GT(done, last_done);
    last_done = done;
  });
  EXPECT_EQ(dumpAll(two), dumpAll(one));
  EXPECT_EQ(progress_calls, 6);
  EXPECT_EQ(last_done, 12);
  EXPECT_EQ(dumpAll(runTasks(cases, tasks, fakeTask, 5)), dumpAll(one));
}

/// Pids of this process's children (zombies included), from /proc.
std::vector<pid_t> childProcesses() {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const std::size_t paren = text.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(text.substr(paren + 1));
    std::string state;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == getpid()) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

/// A case that never ends (a worker computing when the run is cancelled).
std::vector<CaseResult> endlessTask(const std::vector<CaseSpec>&) {
  for (;;) pause();
}

TEST(Workers, ACancelledRunThrowsWithEveryWorkerGone) {
  const auto cases = fakeCases(8);
  std::vector<Task> tasks;
  for (int g = 0; g < 4; ++g) tasks.push_back({{2 * g, 2 * g + 1}, 1.0});
  ASSERT_TRUE(childProcesses().empty());
  // The parent asks while the workers compute: the third question says stop. Without the
  // cancellation the run would never end (every task is endless).
  int asked = 0;
  std::vector<pid_t> seen;
  const CancelFunction cancel = [&]() {
    if (++asked == 2) seen = childProcesses();
    return asked >= 3;
  };
  EXPECT_THROW(runTasks(cases, tasks, endlessTask, 2, {}, cancel), RunCancelled);
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(seen.size(), 2u);             // both workers were running
  EXPECT_TRUE(childProcesses().empty());  // killed and reaped
  for (pid_t p : seen) EXPECT_FALSE(fs::exists("/proc/" + std::to_string(p)));
  // The signal handling is the CLI's again afterwards: a run without cancellation is whole.
  EXPECT_EQ(runTasks(cases, tasks, fakeTask, 2).size(), 8u);

  // In process: asked before every task; the tasks after the answer never run.
  int run = 0;
  asked = 0;
  const TaskFunction counting = [&](const std::vector<CaseSpec>& specs) {
    ++run;
    return fakeTask(specs);
  };
  EXPECT_THROW(runTasks(cases, tasks, counting, 0, {}, [&]() { return ++asked >= 3; }),
               RunCancelled);
  EXPECT_EQ(run, 2);
  // A RunCancelled out of a task stops the run, not turned into a failed case.
  EXPECT_THROW(
      runTasks(
          cases, tasks,
          [](const std::vector<CaseSpec>&) -> std::vector<CaseResult> { throw RunCancelled(); }, 0),
      RunCancelled);
}

TEST(Workers, TasksAreSplitByCost) {
  RunInfo info;
  info.estimator_names = {"a", "m", "b", "m2"};
  info.estimator_types = {"ekf-paper", "mhe", "ekf", "mhe"};
  info.scenarios.resize(1);
  info.scenarios[0].duration_s = 10;
  info.excitations = {0.5, 0.8};
  info.sweep_size = 2;
  info.reference_index = 1;
  info.seeds = 2;
  const auto cases = enumerateCases(info);
  const auto tasks = makeTasks(info, cases);
  // Per group: the first MHE with both EKFs (one simulation), the second MHE alone.
  ASSERT_EQ(tasks.size(), 8u);
  std::vector<int> seen(cases.size(), 0);
  for (const auto& t : tasks) {
    for (int id : t.case_ids) {
      ++seen[id];
      EXPECT_EQ(cases[id].group, cases[t.case_ids[0]].group);
    }
    if (t.case_ids.size() == 1) {
      EXPECT_EQ(cases[t.case_ids[0]].estimator, 3);
      EXPECT_DOUBLE_EQ(t.cost, 500.0);
    } else {
      ASSERT_EQ(t.case_ids.size(), 3u);
      EXPECT_EQ(cases[t.case_ids[0]].estimator, 0);
      EXPECT_EQ(cases[t.case_ids[1]].estimator, 1);
      EXPECT_EQ(cases[t.case_ids[2]].estimator, 2);
      EXPECT_DOUBLE_EQ(t.cost, 520.0);
    }
  }
  for (int n : seen) EXPECT_EQ(n, 1);
  // Without a heavy estimator: one task per group.
  info.estimator_types = {"ekf-paper", "ekf", "ekf", "ekf"};
  EXPECT_EQ(makeTasks(info, enumerateCases(info)).size(), 4u);
}

/// The shipped smoke suite (26 s sawtooth, EKFs, 2 seeds, 2 grid points).
Suite smokeSuite() {
  return Suite::fromFile(std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/smoke.yaml");
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A path in the test's own temporary directory, not yet created (a run's --out).
fs::path tempDir(const std::string& name) { return test_support::testDir() / name; }

/// Everything in a run directory that must not depend on jobs, shards or order.
void expectSameOutputs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(stripTiming(readSummaryJson((a / "summary.json").string())),
            stripTiming(readSummaryJson((b / "summary.json").string())));
  for (const char* f :
       {"comparison_steps.csv", "comparison_sweep.csv", "traces/ekf.csv", "traces/ekf-paper.csv"}) {
    EXPECT_EQ(readFile(a / f), readFile(b / f)) << f;
  }
}

TEST(Runner, JobsOneAndTwoGiveIdenticalResults) {
  const Suite suite = smokeSuite();
  const fs::path d1 = tempDir("jobs1"), d2 = tempDir("jobs2");
  RunOptions o;
  o.figures = false;
  o.out_dir = d1.string();
  o.jobs = 1;
  const RunOutput r1 = runSuite(suite, o);
  o.out_dir = d2.string();
  o.jobs = 2;
  const RunOutput r2 = runSuite(suite, o);
  ASSERT_EQ(r1.results.size(), 8u);  // 2 excitations x 2 seeds x 2 estimators
  for (const auto& r : r1.results) EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(stripTiming(r1.summary), stripTiming(r2.summary));
  expectSameOutputs(d1, d2);
  // The reference is on the grid: 2 steps per run, 2 seeds.
  const json& e = r1.summary["estimators"]["ekf"];
  ASSERT_EQ(e["steps"].size(), 2u);
  EXPECT_EQ(e["steps"][0]["runs"], 2);
  EXPECT_DOUBLE_EQ(e["steps"][0]["t"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(e["steps"][0]["lambda_after"].get<double>(), 0.6);
  EXPECT_EQ(e["sweep"].size(), 2u);
  EXPECT_EQ(e["sweep"][1]["steps"], 4);
  // The seeds differ (noise), the simulation is shared by the estimators.
  const std::string t_ekf = readFile(d1 / "traces/ekf.csv");
  EXPECT_GT(t_ekf.size(), 1000u);
}

TEST(Runner, EstimatorsModelTheScenariosBikeUnlessToldOtherwise) {
  const std::string data = MOTOMU_DATA_DIR;
  const fs::path dir = tempDir("bike");
  fs::create_directories(dir);
  auto run = [&](const std::string& name, const std::string& bike_key,
                 const std::string& estimator) {
    const fs::path file = dir / (name + ".yaml");
    std::ofstream(file) << "name: " << name << "\nscenarios: " << data
                        << "/benchmarks/scenarios/paper_sawtooth_touring.yaml\n"
                        << "estimators: [" << estimator << "]\n"
                        << "sweep: [0.8]\nreference_excitation: 0.8\nseeds: 1\n"
                        << "duration_s: 14\ntrace_rate_hz: 50\n"
                        << bike_key;
    RunOptions o;
    o.figures = false;
    o.jobs = 1;
    o.out_dir = (dir / name).string();
    const RunOutput r = runSuite(Suite::fromFile(file.string()), o);
    for (const auto& c : r.results) EXPECT_TRUE(c.ok) << c.message;
    return std::make_pair(r.summary, readFile(dir / name / "traces/ekf.csv"));
  };
  const auto by_scenario = run("scenario", "", "ekf");
  const auto by_config = run("config", "estimator_bike: estimator\n", "ekf");
  const auto named =
      run("named", "estimator_bike: estimator\n",
          "{use: ekf, name: ekf, model: {bike: " + data + "/data/bikes/touring.yaml}}");
  EXPECT_EQ(by_scenario.first["settings"]["estimator_bike"], "scenario");
  EXPECT_EQ(by_config.first["settings"]["estimator_bike"], "estimator");
  ASSERT_GT(by_scenario.second.size(), 1000u);
  // The touring scenario's bike is the estimator's, as if its config named it ...
  EXPECT_EQ(by_scenario.second, named.second);
  // ... and not the config's default bike (the sport tourer).
  EXPECT_NE(by_scenario.second, by_config.second);
}

TEST(Runner, ShardsMergeToTheSameOutputs) {
  const Suite suite = smokeSuite();
  const fs::path whole = tempDir("whole"), s1 = tempDir("shard1"), s2 = tempDir("shard2"),
                 s3 = tempDir("shard3"), merged = tempDir("merged");
  RunOptions o;
  o.figures = false;
  o.jobs = 2;
  o.out_dir = whole.string();
  runSuite(suite, o);
  o.jobs = 1;
  o.shard_n = 3;
  const fs::path dirs[] = {s1, s2, s3};
  std::size_t n = 0;
  for (int k = 1; k <= 3; ++k) {
    o.shard_k = k;
    o.out_dir = dirs[k - 1].string();
    const RunOutput r = runSuite(suite, o);
    EXPECT_TRUE(r.summary.is_null());
    EXPECT_TRUE(fs::exists(r.shard_file));
    n += r.results.size();
  }
  EXPECT_EQ(n, 8u);
  // Incomplete: an error naming the missing shard.
  try {
    mergeShards({s1.string(), s3.string()}, merged.string(), false);
    FAIL() << "merge of 2 of 3 shards must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing shards: 2/3"), std::string::npos) << e.what();
  }
  // Twice the same shard: an error.
  EXPECT_THROW(
      mergeShards({s1.string(), s1.string(), s2.string(), s3.string()}, merged.string(), false),
      InputError);
  const RunOutput m = mergeShards({s3.string(), s1.string(), s2.string()}, merged.string(), false);
  EXPECT_EQ(m.results.size(), 8u);
  expectSameOutputs(whole, merged);
  // A whole run's own cases directory merges too (regenerates the report).
  const fs::path again = tempDir("again");
  mergeShards({whole.string()}, again.string(), false);
  expectSameOutputs(whole, again);
}

TEST(Runner, ShardsOfDifferentSuitesDoNotMerge) {
  Suite a = smokeSuite();
  Suite b = smokeSuite();
  b.seeds = 1;
  const fs::path da = tempDir("suite_a"), db = tempDir("suite_b"), out = tempDir("mixed");
  RunOptions o;
  o.figures = false;
  o.shard_n = 2;
  o.shard_k = 1;
  o.out_dir = da.string();
  runSuite(a, o);
  o.shard_k = 2;
  o.out_dir = db.string();
  runSuite(b, o);
  try {
    mergeShards({da.string(), db.string()}, out.string(), false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different suite or settings"), std::string::npos);
  }
}

TEST(Runner, CachedTruthAndResampledSeedsEqualAFreshSimulation) {
  // Groups in an order that makes the truth cache switch excitation and come back; every case
  // must equal a replay on simulate() with the case's excitation and seed.
  const Suite suite = smokeSuite();
  SuiteRunner runner(suite);
  const std::vector<CaseSpec> all = enumerateCases(runner.info());
  std::map<int, std::vector<CaseSpec>> groups;
  for (const auto& c : all) groups[c.group].push_back(c);
  ASSERT_EQ(groups.size(), 4u);  // 2 excitations x 2 seeds
  int checked = 0;
  for (int g : {1, 2, 0, 3, 1}) {
    const std::vector<CaseResult> results = runner.runTask(groups[g]);
    ASSERT_EQ(results.size(), groups[g].size());
    for (std::size_t i = 0; i < results.size(); ++i) {
      const CaseSpec& c = groups[g][i];
      const CaseResult& r = results[i];
      ASSERT_TRUE(r.ok) << r.message;
      Scenario sc = Scenario::fromYamlFile(suite.scenarios[c.scenario]);
      sc.duration = *suite.duration_s;
      sc.setExcitation(c.excitation);
      sc.seed = static_cast<std::uint64_t>(c.seed);
      const SimulationResult sim = simulate(sc);
      const EstimatorSpec& spec = suite.estimators[c.estimator];
      auto est = estimatorRegistry().build(ConfigMap(spec.config, spec.file, spec.prefix));
      std::vector<double> t, mu_true, mu_hat;
      for (std::size_t k = 0; k < sim.log.samples.size(); ++k) {
        t.push_back(sim.log.samples[k].t);
        mu_true.push_back(sim.log.truth[k].mu_max);
        mu_hat.push_back(est->update(sim.log.samples[k]).mu_max);
      }
      const RunMetrics m = computeRunMetrics(
          t, mu_true, mu_hat, runner.info().scenarios[c.scenario].step_times, suite.metrics);
      ASSERT_TRUE(m.rmse && r.metrics.rmse);
      EXPECT_EQ(*r.metrics.rmse, *m.rmse) << "case " << c.id;  // bit for bit
      ASSERT_EQ(r.metrics.windows.size(), m.windows.size());
      for (std::size_t w = 0; w < m.windows.size(); ++w) {
        EXPECT_EQ(r.metrics.windows[w].delay_s, m.windows[w].delay_s) << "case " << c.id;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);
}

TEST(Runner, FailingSimulationIsReportedNotCounted) {
  // An excitation the manoeuvre rejects is refused when the suite is loaded (before any case).
  Suite s = smokeSuite();
  s.sweep = {0.8, 1.5};
  const fs::path d = tempDir("failing");
  RunOptions o;
  o.figures = false;
  o.out_dir = d.string();
  EXPECT_THROW(runSuite(s, o), InputError);
  // Cases that fail while running (a simulation error, a worker crash) are reported, not
  // counted: every case at the top grid point failed.
  s.sweep = {0.6, 0.8};
  RunOutput r = runSuite(s, o);
  for (auto& c : r.results) {
    if (enumerateCases(r.info)[c.id].excitation_index == 1) {
      CaseResult failed;
      failed.id = c.id;
      failed.estimator = c.estimator;
      c = failed;
      c.message = "simulation failed: injected";
    }
  }
  const json summary = buildSummary(r.info, r.results, r.wall_time_s, o.jobs);
  const json& e = summary["estimators"]["ekf"];
  EXPECT_EQ(e["failed_cases"].size(), 2u);  // 2 seeds at e = 0.8
  EXPECT_NE(e["failed_cases"][0]["message"].get<std::string>().find("simulation failed"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(e["sweep"][1]["converged_fraction"].get<double>(), 0.0);
  EXPECT_EQ(e["sweep"][1]["steps"], 4);
  EXPECT_TRUE(e["sweep"][1]["delay_median_s"].is_null());
  EXPECT_TRUE(e["excitation_threshold"].is_null());  // the top of the grid fails
  EXPECT_EQ(summary["cases"]["failed"], 4);
  const std::string md = comparisonMarkdown(summary);
  EXPECT_NE(md.find("4 of 8 cases failed"), std::string::npos) << md;
}

TEST(Cli, RunShardsAndMergeFromTheCommandLine) {
  const fs::path d = tempDir("cli");
  const std::string cli = MOTOMU_CLI;
  const std::string suite = std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/smoke.yaml";
  const std::string base = cli + " run " + suite + " --no-figures --seeds 1 --jobs 2 ";
  ASSERT_EQ(std::system((base + "--out " + (d / "a").string() + " > /dev/null").c_str()), 0);
  ASSERT_EQ(
      std::system((base + "--shard 1/2 --out " + (d / "b").string() + " > /dev/null").c_str()), 0);
  ASSERT_EQ(
      std::system((base + "--shard 2/2 --out " + (d / "b").string() + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((cli + " merge " + (d / "b").string() + " --no-figures > " +
                         (d / "merge.txt").string())
                            .c_str()),
            0);
  expectSameOutputs(d / "a", d / "b");
  EXPECT_NE(readFile(d / "merge.txt").find("| ekf-paper | ekf-paper |"), std::string::npos);
  EXPECT_NE(
      std::system((base + "--shard 3/2 --out " + (d / "c").string() + " 2> /dev/null").c_str()), 0);
}

TEST(Cli, BadRunArgumentsExitTwoNamingTheOption) {
  const std::string suite = std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/smoke.yaml";
  for (const std::string bad : {"--jobs 0", "--seeds -1", "--seeds 0", "--shard 0/2", "--shard 3/2",
                                "--shard x", "--no-such-option"}) {
    const test_support::CliResult r =
        test_support::runCli("run '" + suite + "' --no-figures --out /nonexistent/never " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.all();
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << bad << ": " << r.err;
  }
}

}  // namespace
}  // namespace motomu::harness
