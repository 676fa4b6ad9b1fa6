/// @file test_run_reliability.cpp
/// `motomu run` and `merge` under hostile use: suites checked whole before a case runs (names,
/// durations, excitations the scenarios cannot run), the output directory checked first, stale
/// reports of another run cleared, shards of edited inputs refused, and no worker outliving a
/// run whose parent was signalled or killed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"

namespace motomu::harness {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kData = MOTOMU_DATA_DIR;
const std::string kScenario = kData + "/benchmarks/scenarios/paper_sawtooth.yaml";

fs::path scratch(const std::string& name) {
  const fs::path d = test_support::testDir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

/// A smoke-like suite (EKFs, 26 s, 1 seed) with `extra` lines; scenario paths absolute.
std::string suiteText(const std::string& name, const std::string& scenario,
                      const std::string& extra) {
  return "name: " + name + "\nscenarios: " + scenario +
         "\nduration_s: 26.0\nestimators: [ekf-paper, ekf]\nseeds: 1\n" + extra;
}

InputError loadError(const std::string& path) {
  try {
    const Suite s = Suite::fromFile(path);
    s.validateEstimators();
    SuiteRunner runner(s);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted " << path;
  return InputError("", 0, "", "");
}

TEST(SuiteChecks, NamesThatEscapeTheResultsDirectoryAreRefused) {
  const fs::path d = scratch("names");
  for (const std::string name : {"../escaped", "\"\"", "a/b", ".hidden", "'a b'"}) {
    SCOPED_TRACE(name);
    const std::string p = writeFile(d / "s.yaml", suiteText(name, kScenario, "sweep: [0.8]\n"));
    const InputError e = loadError(p);
    EXPECT_EQ(e.key(), "name");
    EXPECT_EQ(e.line(), 1);
  }
  const std::string ok = writeFile(d / "ok.yaml", suiteText("my-suite_2.v1", kScenario, ""));
  EXPECT_EQ(Suite::fromFile(ok).name, "my-suite_2.v1");
}

TEST(SuiteChecks, RangesTheScenarioCannotRunAreRefusedAtLoad) {
  const fs::path d = scratch("ranges");
  struct Case {
    std::string extra, key;
    int line;
  };
  // Lines: 1 name, 2 scenarios, 3 duration_s, 4 estimators, 5 seeds, 6 the extra line.
  for (const Case& c :
       {Case{"sweep: [0.8, 1.5]\n", "sweep", 6}, Case{"sweep: [0.001, 0.8]\n", "sweep", 6},
        Case{"sweep: [0.6, 0.8]\nreference_excitation: 1.5\n", "reference_excitation", 7}}) {
    SCOPED_TRACE(c.extra);
    const std::string p = writeFile(d / "s.yaml", suiteText("r", kScenario, c.extra));
    const InputError e = loadError(p);
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.key(), c.key);
    EXPECT_EQ(e.line(), c.line);
    EXPECT_NE(std::string(e.what()).find("excitation"), std::string::npos) << e.what();
  }
  std::string long_run = suiteText("r", kScenario, "");
  long_run.replace(long_run.find("duration_s: 26.0"), 16, "duration_s: 100000");
  const InputError e = loadError(writeFile(d / "long.yaml", long_run));
  EXPECT_EQ(e.key(), "duration_s");
  EXPECT_EQ(e.line(), 3);
  // A manoeuvre without an excitation cannot run a sweep.
  const std::string coast =
      writeFile(d / "coast.yaml", "bike: " + kData +
                                      "/data/bikes/sport_tourer.yaml\nduration: 5\n"
                                      "manoeuvre:\n  type: coast_down\n");
  const InputError c = loadError(writeFile(d / "c.yaml", suiteText("r", coast, "")));
  EXPECT_EQ(c.key(), "sweep");
  EXPECT_NE(std::string(c.what()).find("no excitation"), std::string::npos) << c.what();
}

TEST(OutputDirectory, AFileAsOutputIsRefusedBeforeAnyCaseRuns) {
  const fs::path d = scratch("outfile");
  const std::string file = writeFile(d / "taken", "x");
  const std::string suite = kData + "/benchmarks/suites/paper.yaml";  // minutes if it ran
  for (const std::string& out : {file, file + "/sub"}) {
    const auto t0 = Clock::now();
    const test_support::CliResult r =
        test_support::runCli("run '" + suite + "' --no-figures --out '" + out + "'");
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
    EXPECT_LT(s, 60.0);  // refused at load, not after computing 840 cases (minutes)
  }
  // A non-empty directory that is not a run directory is not written into.
  writeFile(d / "notes.txt", "mine");
  const test_support::CliResult r =
      test_support::runCli("run '" + suite + "' --no-figures --out '" + d.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("holds no motomu run"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "notes.txt"));
}

TEST(OutputDirectory, ASecondRunOnTheSameDirectoryIsRefusedWhileTheFirstWrites) {
  const fs::path d = scratch("locked");
  fs::create_directories(d / "cases");
  writeFile(d / "cases/shard-1-of-1.jsonl", "old");
  writeFile(d / "summary.json", "the first run's");
  const std::string suite = kData + "/benchmarks/suites/smoke.yaml";
  const std::string run =
      "run '" + suite + "' --no-figures --seeds 1 --jobs 1 --out '" + d.string() + "' ";
  {
    // This process is the first run (it holds the lock); the CLI is the second.
    const OutputDirectoryLock first = prepareOutputDirectory(d.string(), StaleShards::kKeep);
    writeFile(d / "summary.json", "the first run's");
    for (const std::string& args : {run, run + "--shard 1/2"}) {
      const auto r = test_support::runCli(args);
      EXPECT_EQ(r.exit_code, 2) << r.all();
      EXPECT_NE(r.err.find("key '--out'"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("is locked"), std::string::npos) << r.err;
      EXPECT_EQ(test_support::readTextFile(d / "summary.json"), "the first run's");
    }
  }
  {
    // Shards of one run share the directory; a whole run or a merge does not.
    const OutputDirectoryLock shard1 =
        prepareOutputDirectory(d.string(), StaleShards::kKeep, DirectoryLock::kShared);
    const OutputDirectoryLock shard2 =
        prepareOutputDirectory(d.string(), StaleShards::kKeep, DirectoryLock::kShared);
    const auto r = test_support::runCli(run);
    EXPECT_EQ(r.exit_code, 2) << r.all();
    EXPECT_THROW((void)prepareOutputDirectory(d.string(), StaleShards::kKeep), InputError);
  }
  // Released when the first ends: the run goes ahead.
  EXPECT_EQ(test_support::runCli(run).exit_code, 0);
}

TEST(OutputDirectory, StaleReportsOfAnotherRunAreCleared) {
  const fs::path d = scratch("stale");
  fs::create_directories(d / "cases");
  fs::create_directories(d / "traces");
  fs::create_directories(d / "figures");
  for (const char* f : {"summary.json", "comparison.md", "comparison.csv", "traces/ekf.csv",
                        "figures/x.png", "cases/shard-1-of-3.jsonl"}) {
    writeFile(d / f, "old");
  }
  (void)prepareOutputDirectory(d.string(), StaleShards::kKeep);
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "comparison.md"));
  EXPECT_FALSE(fs::exists(d / "traces/ekf.csv"));
  EXPECT_FALSE(fs::exists(d / "figures"));
  EXPECT_TRUE(fs::exists(d / "cases/shard-1-of-3.jsonl"));  // merge decides about shards
  (void)prepareOutputDirectory(d.string(), StaleShards::kRemoveAll);
  EXPECT_FALSE(fs::exists(d / "cases/shard-1-of-3.jsonl"));
  // A shard run into an earlier whole run's directory leaves no complete-looking report.
  const std::string suite = kData + "/benchmarks/suites/smoke.yaml";
  const std::string base =
      "run '" + suite + "' --no-figures --seeds 1 --jobs 1 --out '" + d.string() + "' ";
  ASSERT_EQ(test_support::runCli(base).exit_code, 0);
  ASSERT_TRUE(fs::exists(d / "summary.json"));
  ASSERT_EQ(test_support::runCli(base + "--shard 1/2").exit_code, 0);
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "comparison.md"));
  EXPECT_TRUE(fs::exists(d / "cases/shard-1-of-2.jsonl"));
  EXPECT_FALSE(fs::exists(d / "cases/shard-1-of-1.jsonl"));
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();  // outputs are renamed into place
  }
}

TEST(MergeChecks, ShardsOfEditedInputsAreRefused) {
  const fs::path d = scratch("edited");
  // A private copy of the scenario (absolute bike/tyre paths) that is edited between shards.
  std::ifstream in(kScenario);
  std::stringstream text;
  text << in.rdbuf();
  std::string sc = text.str();
  for (const char* rel : {"../../data/bikes/", "../../data/tyres/"}) {
    std::string::size_type at;
    while ((at = sc.find(rel)) != std::string::npos) {
      sc.replace(at, 6, kData + "/");
    }
  }
  const std::string scenario = writeFile(d / "sc.yaml", sc);
  const std::string suite =
      writeFile(d / "suite.yaml", suiteText("edited", scenario, "sweep: [0.8]\n"));
  RunOptions o;
  o.figures = false;
  o.jobs = 1;
  o.shard_n = 2;
  o.shard_k = 1;
  o.out_dir = (d / "a").string();
  const RunOutput a = runSuite(Suite::fromFile(suite), o);
  EXPECT_EQ(a.info.input_hashes.count(fs::absolute(scenario).lexically_normal().string()), 1u);
  EXPECT_GE(a.info.input_hashes.size(), 5u);  // suite, scenario, bike, 2 tyres, 2 estimators
  // The same run again merges; an edit of the scenario (a comment only) does not.
  o.shard_k = 2;
  o.out_dir = (d / "b").string();
  runSuite(Suite::fromFile(suite), o);
  EXPECT_NO_THROW(mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string(), false));
  writeFile(d / "sc.yaml", sc + "# edited\n");
  o.out_dir = (d / "c").string();
  runSuite(Suite::fromFile(suite), o);
  try {
    mergeShards({(d / "a").string(), (d / "c").string()}, (d / "m2").string(), false);
    FAIL() << "merged shards of different inputs";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "run.input_hashes");
    EXPECT_NE(std::string(e.what()).find("sc.yaml changed"), std::string::npos) << e.what();
  }
}

/// Direct children of `pid` (from /proc/PID/task/PID/children).
std::vector<pid_t> childrenOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  long c;
  while (in >> c) out.push_back(static_cast<pid_t>(c));
  return out;
}

/// True while `pid` exists and is not a zombie.
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

/// Starts `motomu run` of the paper suite (minutes of work) with 2 workers, waits until both
/// exist, sends `sig` to the parent alone and returns how long the workers outlived it.
double workersOutlive(int sig) {
  const fs::path d = scratch("signal_" + std::to_string(sig));
  const std::string suite = kData + "/benchmarks/suites/paper.yaml";
  const pid_t parent = fork();
  if (parent == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(MOTOMU_CLI, MOTOMU_CLI, "run", suite.c_str(), "--no-figures", "--jobs", "2", "--out",
          d.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::vector<pid_t> workers;
  for (int i = 0; i < 600 && workers.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    workers = childrenOf(parent);
  }
  EXPECT_EQ(workers.size(), 2u) << "the workers did not start";
  kill(parent, sig);
  int status = 0;
  waitpid(parent, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << status;
  const auto t0 = Clock::now();
  double outlived = 0.0;
  for (;;) {
    bool any = false;
    for (pid_t w : workers) any = any || running(w);
    outlived = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!any || outlived > 20.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t w : workers) {
    if (running(w)) kill(w, SIGKILL);  // do not leave them behind if the test fails
  }
  return outlived;
}

TEST(Workers, NothingOutlivesASignalledOrKilledParent) {
  for (int sig : {SIGTERM, SIGINT, SIGKILL}) {
    SCOPED_TRACE(strsignal(sig));
    EXPECT_LT(workersOutlive(sig), 2.0);
  }
}

}  // namespace
}  // namespace motomu::harness
