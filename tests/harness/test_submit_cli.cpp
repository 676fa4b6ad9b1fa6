/// @file test_submit_cli.cpp
/// `motomu submit` and `motomu status` without a cluster: the checks of their inputs (exit 2
/// naming the option), the scripts of --dry-run, the sbatch/scontrol calls and the submission
/// left behind, missing or refusing Slurm programs (nothing queued, DIR as it was), and every
/// state `status` reports, against stand-in sbatch/scontrol/scancel/squeue scripts on PATH.
/// The real cluster: tests/slurm/test_slurm_submit.cpp (ctest slurm_submit_end_to_end).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::readTextFile;
using test_support::runCli;
using test_support::testDir;
using test_support::writeTextFile;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// The smoke suite: 1 scenario x 2 excitations x 2 seeds = 4 simulation groups.
std::string smoke() {
  return fs::canonical(std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/smoke.yaml").string();
}

/// A directory of stand-in programs, each an executable /bin/sh script (`name`, `body`).
fs::path fakeBin(const std::vector<std::pair<std::string, std::string>>& programs) {
  const fs::path bin = testDir() / "bin";
  fs::create_directories(bin);
  for (const auto& [name, body] : programs) {
    writeTextFile(bin / name, "#!/bin/sh\n" + body + "\n");
    chmod((bin / name).c_str(), 0755);
  }
  return bin;
}

/// Runs motomu with `bin` first on PATH (or as the whole PATH when `only`).
CliResult runWith(const fs::path& bin, const std::string& args, bool only = false) {
  return runCli(args, "PATH=" + q(bin) + (only ? "" : ":\"$PATH\"") + " ");
}

/// sbatch that answers job 41 for the held array and "42;cluster" for the merge, recording
/// each call's arguments (one line per call) in CALLS.
std::string recordingSbatch(const fs::path& calls) {
  return "echo \"$*\" >> " + q(calls) +
         "\ncase \"$*\" in *--hold*) echo 41 ;; *) echo '42;cluster' ;; esac";
}

TEST(SubmitCli, BadOptionsExitTwoNamingTheOption) {
  const fs::path out = testDir() / "sub";
  const std::string base = "submit " + q(smoke()) + " --dry-run ";
  const struct {
    std::string args, named;
  } cases[] = {
      {"--shards 5 -o " + q(out), "--shards"},  // 4 groups
      {"--shards 0 -o " + q(out), "--shards"},
      {"--shards 1001 -o " + q(out), "--shards"},
      {"--shards 2 -o " + q(out) + " --time 1:2:3:4", "--time"},
      {"--shards 2 -o " + q(out) + " --time 0", "--time"},
      {"--shards 2 -o " + q(out) + " --time 1-", "--time"},
      {"--shards 2 -o " + q(out) + " --time ten", "--time"},
      {"--shards 2 -o " + q(out) + " --time 99999999999999999999-1", "--time"},
      {"--shards 2 -o " + q(out) + " --time 1--1", "--time"},
      {"--shards 2 -o " + q(out) + " --partition 'a b'", "--partition"},
      {"--shards 2 -o " + q(out) + " --cpus 0", "--cpus"},
      {"--shards 2 -o " + q(testDir() / "a%b"), "--out"},
      {"--shards 2 -o " + q(testDir() / "a b"), "--out"},
      {"--shards 2 -o " + q(MOTOMU_DATA_DIR), "--out"},  // not empty
      {"--shards 2 -o " + q(smoke()), "--out"},          // a file
  };
  for (const auto& c : cases) {
    const CliResult r = runCli(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.all();
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.args << "\n" << r.err;
  }
  const CliResult missing =
      runCli("submit " + q(testDir() / "none.yaml") + " --shards 1 -o " + q(out));
  EXPECT_EQ(missing.exit_code, 2) << missing.all();
  EXPECT_NE(missing.err.find("SUITE"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
  // Accepted time formats.
  for (const char* t : {"30", "30:00", "2:00:00", "1-0", "1-2:30", "1-02:30:00"}) {
    const CliResult r = runCli(base + "--shards 2 -o " + q(out) + " --time " + t);
    EXPECT_EQ(r.exit_code, 0) << t << "\n" << r.all();
  }
}

TEST(SubmitCli, DryRunPrintsBothJobsAndWritesNothing) {
  const fs::path out = testDir() / "dry";
  const CliResult r =
      runCli("submit " + q(smoke()) + " --shards 4 -o " + q(out) +
             " --quick --cpus 2 --partition short --time 10:00 --figure-format svg --dry-run");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  const std::string motomu = fs::canonical(test_support::cliPath()).string();
  for (const std::string& line :
       {std::string("#SBATCH --array=1-4"), std::string("#SBATCH --cpus-per-task=2"),
        std::string("#SBATCH --partition=short"), std::string("#SBATCH --time=10:00"),
        "#SBATCH --output=" + (out / "logs/shard-%a.out").string(),
        "#SBATCH --output=" + (out / "logs/merge.out").string(),
        std::string("#SBATCH --kill-on-invalid-dep=yes"),
        "exec '" + motomu + "' run '" + smoke() + "' --shard \"$SLURM_ARRAY_TASK_ID/4\" --jobs 2",
        "--out '" + (out / "shards").string() + "/'\"$SLURM_ARRAY_TASK_ID\" --no-figures --quick",
        "merge \"${shards[@]}\" --out '" + (out / "report").string() + "' --figure-format svg",
        "sbatch --parsable --hold " + (out / "array.sbatch").string(),
        "sbatch --parsable --dependency=afterok:ARRAY_JOB " + (out / "merge.sbatch").string(),
        std::string("scontrol release ARRAY_JOB"),
        std::string("nothing written, nothing submitted")}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(SubmitCli, SubmitsTheHeldArrayThenTheDependentMergeAndRecordsBoth) {
  const fs::path out = testDir() / "run", calls = testDir() / "calls.txt";
  const fs::path bin = fakeBin({{"sbatch", recordingSbatch(calls)},
                                {"scontrol", "echo \"scontrol $*\" >> " + q(calls)},
                                {"scancel", "echo \"scancel $*\" >> " + q(calls)}});
  const CliResult r = runWith(bin, "submit " + q(smoke()) + " -n 2 -o " + q(out) + " --quick");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.out.find("as array job 41 and the merge as job 42"), std::string::npos) << r.out;
  EXPECT_EQ(readTextFile(calls), "--parsable --hold " + (out / "array.sbatch").string() +
                                     "\n--parsable --dependency=afterok:41 " +
                                     (out / "merge.sbatch").string() + "\nscontrol release 41\n");
  const auto m = nlohmann::json::parse(readTextFile(out / "submission.json"));
  EXPECT_EQ(m["array_job"], "41");
  EXPECT_EQ(m["merge_job"], "42");
  EXPECT_EQ(m["shards"], 2);
  EXPECT_EQ(m["suite"], smoke());
  EXPECT_NE(readTextFile(out / "array.sbatch").find("--shard \"$SLURM_ARRAY_TASK_ID/2\""),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(out / "logs"));
  // A second submission into the same directory is refused, pointing at `status`.
  const CliResult again = runWith(bin, "submit " + q(smoke()) + " -n 2 -o " + q(out));
  EXPECT_EQ(again.exit_code, 2) << again.all();
  EXPECT_NE(again.err.find("earlier submission"), std::string::npos) << again.err;
}

TEST(SubmitCli, MissingOrRefusingSlurmExitsTwoAndLeavesNothing) {
  const fs::path out = testDir() / "refused", calls = testDir() / "calls.txt";
  // No sbatch at all (PATH holds only an empty directory).
  const CliResult missing =
      runWith(fakeBin({}), "submit " + q(smoke()) + " -n 2 -o " + q(out), /*only=*/true);
  EXPECT_EQ(missing.exit_code, 2) << missing.all();
  EXPECT_NE(missing.err.find("sbatch: cannot run it"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("nothing submitted"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
  // sbatch accepts the array but refuses the merge job: the held array is cancelled.
  const fs::path bin = fakeBin(
      {{"sbatch", "echo \"$*\" >> " + q(calls) +
                      "\ncase \"$*\" in *--hold*) echo 41 ;; *) echo 'sbatch: error: Batch job "
                      "submission failed: Invalid partition name specified' >&2; exit 1 ;; esac"},
       {"scontrol", "echo \"scontrol $*\" >> " + q(calls)},
       {"scancel", "echo \"scancel $*\" >> " + q(calls)}});
  fs::create_directories(out);  // an empty directory given: left empty
  const CliResult refused = runWith(bin, "submit " + q(smoke()) + " -n 2 -o " + q(out));
  EXPECT_EQ(refused.exit_code, 2) << refused.all();
  EXPECT_NE(refused.err.find("sbatch: refused the merge job"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("Invalid partition name specified"), std::string::npos) << refused.err;
  EXPECT_NE(readTextFile(calls).find("scancel 41"), std::string::npos) << readTextFile(calls);
  EXPECT_EQ(readTextFile(calls).find("release"), std::string::npos) << readTextFile(calls);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
  // An answer that is not a job id.
  const CliResult odd =
      runWith(fakeBin({{"sbatch", "echo 'Submitted batch job 7'"}, {"scancel", "true"}}),
              "submit " + q(smoke()) + " -n 2 -o " + q(out));
  EXPECT_EQ(odd.exit_code, 2) << odd.all();
  EXPECT_NE(odd.err.find("expected a job id"), std::string::npos) << odd.err;
}

/// A submission of 4 shards (array job 41, merge job 42) with shards `done` finished and a log
/// for each of `logged` (last line LAST).
fs::path fakeSubmission(const std::vector<int>& done, const std::vector<int>& logged) {
  const fs::path dir = testDir() / "submission";
  writeTextFile(dir / "submission.json",
                R"({"suite_name": "smoke", "shards": 4, "array_job": "41", "merge_job": "42"})");
  for (int k : done) {
    writeTextFile(dir / "shards" / std::to_string(k) / "cases" /
                      ("shard-" + std::to_string(k) + "-of-4.jsonl"),
                  "{}\n");
  }
  for (int k : logged) {
    writeTextFile(
        dir / "logs" / ("shard-" + std::to_string(k) + ".out"),
        "Suite smoke\nmotomu: error: something broke in shard " + std::to_string(k) + "\n\n");
  }
  return dir;
}

std::string squeueAnswering(const std::string& lines) { return "printf '" + lines + "'"; }

TEST(StatusCli, ReportsDonePendingRunningAndFailedShards) {
  const fs::path dir = fakeSubmission({1, 2}, {1, 2, 3});
  // Shard 3 has a log and left the queue without its file: failed; 4 pending; merge waits.
  const fs::path bin =
      fakeBin({{"squeue", squeueAnswering("41_4|PENDING|Resources\\n42|PENDING|Dependency\\n")}});
  const CliResult r = runWith(bin, "status " + q(dir));
  EXPECT_EQ(r.exit_code, 4) << r.all();
  EXPECT_NE(r.out.find("Shards done: 2 of 4 (1-2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Pending: 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Failed: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shard 3: motomu: error: something broke in shard 3"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("not yet (merge job 42 PENDING, reason Dependency)"), std::string::npos)
      << r.out;
}

TEST(StatusCli, InProgressIsExitThree) {
  const fs::path dir = fakeSubmission({1, 2}, {1, 2, 3});
  const fs::path bin =
      fakeBin({{"squeue", squeueAnswering("41_3|RUNNING|None\\n41_4|PENDING|"
                                          "Resources\\n42|PENDING|Dependency\\n")}});
  const CliResult r = runWith(bin, "status " + q(dir));
  EXPECT_EQ(r.exit_code, 3) << r.all();
  EXPECT_NE(r.out.find("Running: 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Failed: none"), std::string::npos) << r.out;
}

TEST(StatusCli, MergedIsExitZeroAndJobsLongGoneAreNoError) {
  const fs::path dir = fakeSubmission({1, 2, 3, 4}, {1, 2, 3, 4});
  writeTextFile(dir / "report/summary.json", "{}");
  // The controller forgot the jobs (MinJobAge): squeue's error is no failure.
  const fs::path bin =
      fakeBin({{"squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1"}});
  const CliResult r = runWith(bin, "status " + q(dir));
  EXPECT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.out.find("Shards done: 4 of 4 (1-4)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Merged report: " + (dir / "report/summary.json").string()),
            std::string::npos)
      << r.out;
}

TEST(StatusCli, AMergeThatNeverRanOrFailedIsExitFour) {
  const fs::path dir = fakeSubmission({1, 2, 3}, {1, 2, 3});
  const fs::path bin = fakeBin({{"squeue", "true"}});  // nothing queued any more
  CliResult r = runWith(bin, "status " + q(dir));
  EXPECT_EQ(r.exit_code, 4) << r.all();
  EXPECT_NE(r.out.find("shard 4: not in the queue and never started"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("merge job 42 is not in the queue and never ran"), std::string::npos)
      << r.out;
  writeTextFile(dir / "shards/4/cases/shard-4-of-4.jsonl", "{}\n");
  writeTextFile(dir / "logs/merge.out", "motomu: error: the merge broke\n");
  r = runWith(bin, "status " + q(dir));
  EXPECT_EQ(r.exit_code, 4) << r.all();
  EXPECT_NE(r.out.find("the merge job ended without it: motomu: error: the merge broke"),
            std::string::npos)
      << r.out;
}

TEST(StatusCli, WithoutSqueueUnfinishedShardsAreNotDoneWithTheReason) {
  const fs::path dir = fakeSubmission({1}, {1, 2});
  const CliResult r = runWith(fakeBin({}), "status " + q(dir), /*only=*/true);
  EXPECT_EQ(r.exit_code, 3) << r.all();
  EXPECT_NE(r.out.find("Not done: 2-4 (running or failed: squeue cannot be run"), std::string::npos)
      << r.out;
}

TEST(StatusCli, ADirectoryWithoutASubmissionIsExitTwo) {
  CliResult r = runCli("status " + q(testDir()));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("submission.json"), std::string::npos) << r.err;
  writeTextFile(testDir() / "submission.json", R"({"shards": 0, "array_job": "1"})");
  r = runCli("status " + q(testDir()));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("key 'shards'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace motomu
