/// @file test_slurm_submit.cpp
/// `motomu submit` and `motomu status` on a real Slurm cluster: the single-node cluster of
/// scripts/slurm_local.sh, which runs this program with SLURM_CONF set (ctest
/// `slurm_submit_end_to_end`, label slurm; exit 77 of the script, no cluster possible, is
/// reported SKIPPED). Run alone, without that cluster, every test fails: never a silent pass.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli_runner.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/summary.hpp"

namespace {

namespace fs = std::filesystem;
using motomu::test_support::CliResult;
using motomu::test_support::readTextFile;
using motomu::test_support::runCli;
using motomu::test_support::testDir;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

/// The quick paper suite (2 seeds, 3 excitations, 1 scenario: 6 simulation groups, 18 cases).
fs::path paperSuite() {
  return fs::canonical(fs::path(MOTOMU_DATA_DIR) / "benchmarks/suites/paper.yaml");
}

class SlurmCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* conf = std::getenv("SLURM_CONF");
    ASSERT_TRUE(conf != nullptr && fs::exists(conf))
        << "no Slurm cluster: run this program through scripts/slurm_local.sh (ctest -L slurm)";
  }
};

/// Runs `motomu status DIR` every second until its exit status is no longer 3 ("not yet") or
/// `limit` has passed; returns the last result.
CliResult waitForSubmission(const fs::path& dir, std::chrono::seconds limit) {
  const auto t0 = std::chrono::steady_clock::now();
  CliResult r = runCli("status " + quoted(dir));
  while (r.exit_code == 3 && std::chrono::steady_clock::now() - t0 < limit) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    r = runCli("status " + quoted(dir));
  }
  return r;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST_F(SlurmCluster, ARefusedSubmissionNamesSlurmsReasonAndLeavesNothing) {
  const fs::path dir = testDir() / "refused";
  const CliResult r = runCli("submit " + quoted(paperSuite()) + " --shards 2 --out " + quoted(dir) +
                             " --quick --partition no-such-partition");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("sbatch: refused the array job"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("partition"), std::string::npos) << r.err;  // Slurm's own reason
  EXPECT_NE(r.err.find("nothing submitted"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
  // No job of this submission is left in the queue.
  const std::string queue_file = (testDir() / "squeue.txt").string();
  ASSERT_EQ(std::system(("squeue --noheader --format=%j > '" + queue_file + "'").c_str()), 0);
  EXPECT_EQ(readTextFile(queue_file).find("motomu-paper"), std::string::npos)
      << readTextFile(queue_file);
}

TEST_F(SlurmCluster, FourShardsMergeIntoTheReportOfALocalRun) {
  const fs::path dir = testDir() / "submission";
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult submitted = runCli("submit " + quoted(paperSuite()) + " --shards 4 --out " +
                                     quoted(dir) + " --quick --no-figures --cpus 1");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.all();
  EXPECT_NE(submitted.out.find("as array job"), std::string::npos) << submitted.out;
  const CliResult st = waitForSubmission(dir, std::chrono::seconds(600));
  const double slurm_s = secondsSince(t0);
  ASSERT_EQ(st.exit_code, 0) << st.all() << "\nshard 1 log:\n"
                             << readTextFile(dir / "logs/shard-1.out") << "\nmerge log:\n"
                             << readTextFile(dir / "logs/merge.out");
  EXPECT_NE(st.out.find("Shards done: 4 of 4 (1-4)"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("Failed: none"), std::string::npos) << st.out;
  for (int k = 1; k <= 4; ++k) {
    EXPECT_TRUE(fs::exists(dir / "shards" / std::to_string(k) / "cases" /
                           ("shard-" + std::to_string(k) + "-of-4.jsonl")))
        << k;
  }

  // The same suite in one local run: the merged report must equal it apart from the timing keys.
  const fs::path local = testDir() / "local";
  const auto t1 = std::chrono::steady_clock::now();
  const CliResult ran = runCli("run " + quoted(paperSuite()) +
                               " --quick --no-figures --jobs 2 --out " + quoted(local));
  ASSERT_EQ(ran.exit_code, 0) << ran.all();
  std::cout << "[ info ] submit to merged report on the local cluster: " << slurm_s
            << " s; the same suite run locally (--jobs 2): " << secondsSince(t1) << " s\n";
  using motomu::harness::readSummaryJson;
  using motomu::harness::stripTiming;
  const auto merged = readSummaryJson((dir / "report/summary.json").string());
  const auto whole = readSummaryJson((local / "summary.json").string());
  EXPECT_EQ(merged["cases"]["total"], 18) << merged["cases"].dump();
  EXPECT_EQ(stripTiming(merged), stripTiming(whole));
  for (const char* f : {"comparison_steps.csv", "comparison_sweep.csv", "traces/ekf-paper.csv",
                        "traces/ekf.csv", "traces/mhe.csv"}) {
    const std::string a = readTextFile(dir / "report" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, readTextFile(local / f)) << f;
  }
}

}  // namespace
