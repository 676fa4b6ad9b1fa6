#pragma once
/// @file slurm_jobs.hpp
/// What `motomu submit` and `motomu status` share: the layout of a submission directory and
/// running Slurm's client programs (sbatch, squeue) with their output captured.

#include <filesystem>
#include <string>
#include <vector>

namespace motomu::cli {

/// The files of a submission directory DIR (docs/cli.md, "Slurm: submit, status").
struct SubmissionLayout {
  std::filesystem::path dir;
  std::filesystem::path manifest() const { return dir / "submission.json"; }
  std::filesystem::path arrayScript() const { return dir / "array.sbatch"; }
  std::filesystem::path mergeScript() const { return dir / "merge.sbatch"; }
  std::filesystem::path logs() const { return dir / "logs"; }
  /// DIR/logs/shard-K.out: what array task K printed (Slurm's --output, %a = K).
  std::filesystem::path shardLog(int k) const {
    return logs() / ("shard-" + std::to_string(k) + ".out");
  }
  std::filesystem::path mergeLog() const { return logs() / "merge.out"; }
  /// DIR/shards/K: the --out of `motomu run --shard K/N` in array task K.
  std::filesystem::path shardDir(int k) const { return dir / "shards" / std::to_string(k); }
  /// DIR/shards/K/cases/shard-K-of-N.jsonl: present once shard K finished (written atomically).
  std::filesystem::path shardFile(int k, int n) const {
    return shardDir(k) / "cases" /
           ("shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl");
  }
  /// DIR/report: the --out of the merge job; complete when summary.json exists (written last).
  std::filesystem::path report() const { return dir / "report"; }
};

/// The outcome of running a program.
struct ProgramResult {
  bool started = false;  ///< false: the program could not be run (see start_error)
  std::string start_error;
  int exit_code = -1;  ///< -1 when it did not exit normally (a signal)
  std::string out, err;
};

/// Runs `argv[0]` (looked up on PATH) with `argv`, stdin from /dev/null, and returns its
/// exit status, stdout and stderr. Never throws for a program that is missing or fails.
ProgramResult runProgram(const std::vector<std::string>& argv);

/// The last non-empty line of `text` (trailing whitespace removed); "" when there is none.
std::string lastLine(const std::string& text);

}  // namespace motomu::cli
