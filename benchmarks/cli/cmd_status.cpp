/// @file cmd_status.cpp
/// `motomu status DIR`: the state of a `motomu submit` submission: how many shards are done of
/// N, which are pending, running or failed (with the last line of their log), and whether the
/// merged report exists (docs/cli.md, "Slurm: submit, status").
/// Exit codes: 0 the merged report exists, 3 not yet (nothing failed so far), 4 a shard or the
/// merge failed (the report will not appear without a new submission), 2 DIR is not a
/// submission.

#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/path_checks.hpp"
#include "slurm_jobs.hpp"

namespace motomu::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kExitInProgress = 3;
constexpr int kExitFailed = 4;

struct StatusArgs {
  std::string dir;
};

/// A job of the submission as squeue shows it.
struct QueuedJob {
  std::string state;   ///< e.g. PENDING, RUNNING, COMPLETING
  std::string reason;  ///< e.g. Dependency, Resources, None
};

/// What squeue says about the submission's jobs: array task K under "A_K", the merge under its
/// id. `known` is false when squeue could not be asked (then `problem` says why).
struct Queue {
  bool known = false;
  std::string problem;
  std::map<std::string, QueuedJob> jobs;
};

Queue askQueue(const std::string& array_job, const std::string& merge_job) {
  Queue q;
  const ProgramResult r =
      runProgram({"squeue", "--noheader", "--array", "--jobs=" + array_job + "," + merge_job,
                  "--format=%i|%T|%r"});
  if (!r.started) {
    q.problem = "squeue cannot be run (" + r.start_error + ")";
    return q;
  }
  if (r.exit_code != 0) {
    // Jobs that ended long ago (MinJobAge) are no longer known to the controller.
    if (r.err.find("Invalid job id") != std::string::npos) {
      q.known = true;
    } else {
      q.problem = "squeue failed: " + lastLine(r.err);
    }
    return q;
  }
  q.known = true;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t a = line.find('|');
    const std::size_t b = line.find('|', a == std::string::npos ? a : a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    std::string id = line.substr(0, a);
    id.erase(0, id.find_first_not_of(' '));
    q.jobs[id] = {line.substr(a + 1, b - a - 1), lastLine(line.substr(b + 1))};
  }
  return q;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// "1-3, 5, 7-8"; "none" for an empty list.
std::string ranges(const std::vector<int>& ks) {
  if (ks.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < ks.size();) {
    std::size_t j = i;
    while (j + 1 < ks.size() && ks[j + 1] == ks[j] + 1) ++j;
    if (!s.empty()) s += ", ";
    s += std::to_string(ks[i]) + (j > i ? "-" + std::to_string(ks[j]) : "");
    i = j + 1;
  }
  return s;
}

/// The submission's manifest. @throws InputError naming the file and key when it is missing or
/// not one written by `motomu submit`.
nlohmann::json readManifest(const SubmissionLayout& layout) {
  const std::string path = layout.manifest().string();
  if (!isRegularFile(layout.manifest())) {
    throw InputError(path, 0, "",
                     "no such file: '" + layout.dir.string() +
                         "' is not a directory written by `motomu submit`");
  }
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(readText(layout.manifest()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!m.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  const auto& shards = m["shards"];
  if (!shards.is_number_integer() || shards.get<int>() < 1 || shards.get<int>() > 1000) {
    throw InputError(path, 0, "shards", "expected an integer 1..1000");
  }
  for (const char* key : {"array_job", "merge_job"}) {
    const auto& id = m[key];
    if (!id.is_string() || id.get<std::string>().empty() ||
        id.get<std::string>().find_first_not_of("0123456789") != std::string::npos) {
      throw InputError(path, 0, key, "expected a Slurm job id (digits)");
    }
  }
  return m;
}

int status(const StatusArgs& a) {
  const SubmissionLayout layout{fs::absolute(a.dir).lexically_normal()};
  const nlohmann::json m = readManifest(layout);
  const int n = m["shards"].get<int>();
  const std::string array_job = m["array_job"].get<std::string>();
  const std::string merge_job = m["merge_job"].get<std::string>();
  // The queue first, then the files: a job that ends in between is then seen finished, never
  // taken for one that left the queue without its output.
  const Queue queue = askQueue(array_job, merge_job);
  std::vector<int> done, pending, running, unknown;
  std::vector<std::pair<int, std::string>> failed;
  for (int k = 1; k <= n; ++k) {
    if (isRegularFile(layout.shardFile(k, n))) {
      done.push_back(k);
      continue;
    }
    const auto job = queue.jobs.find(array_job + "_" + std::to_string(k));
    if (job != queue.jobs.end()) {
      (job->second.state == "PENDING" ? pending : running).push_back(k);
    } else if (!queue.known) {
      unknown.push_back(k);
    } else if (isRegularFile(layout.shardLog(k))) {
      const std::string last = lastLine(readText(layout.shardLog(k)));
      failed.emplace_back(
          k, (last.empty() ? "(empty log)" : last) + "  [" + layout.shardLog(k).string() + "]");
    } else {
      failed.emplace_back(k, "not in the queue and never started (no log)");
    }
  }
  const bool merged = isRegularFile(layout.report() / "summary.json");
  std::cout << "Submission " << layout.dir.string() << ": suite "
            << m.value("suite_name", std::string("?")) << ", " << n << " shard(s) in array job "
            << array_job << ", merge job " << merge_job << "\n";
  std::cout << "Shards done: " << done.size() << " of " << n << " (" << ranges(done) << ")\n";
  if (!running.empty()) std::cout << "Running: " << ranges(running) << "\n";
  if (!pending.empty()) std::cout << "Pending: " << ranges(pending) << "\n";
  if (!unknown.empty()) {
    std::cout << "Not done: " << ranges(unknown) << " (running or failed: " << queue.problem
              << ")\n";
  }
  std::cout << "Failed: " << (failed.empty() ? "none" : std::to_string(failed.size())) << "\n";
  for (const auto& [k, why] : failed) std::cout << "  shard " << k << ": " << why << "\n";
  bool merge_failed = false;
  std::cout << "Merged report: ";
  if (merged) {
    std::cout << (layout.report() / "summary.json").string() << "\n";
  } else if (const auto job = queue.jobs.find(merge_job); job != queue.jobs.end()) {
    std::cout << "not yet (merge job " << merge_job << " " << job->second.state << ", reason "
              << job->second.reason << ")\n";
  } else if (!queue.known) {
    std::cout << "not yet (" << queue.problem << ")\n";
  } else if (isRegularFile(layout.mergeLog())) {
    merge_failed = true;
    std::cout << "missing: the merge job ended without it: "
              << lastLine(readText(layout.mergeLog())) << "  [" << layout.mergeLog().string()
              << "]\n";
  } else {
    merge_failed = true;
    std::cout << "missing: merge job " << merge_job
              << " is not in the queue and never ran (cancelled after a failed shard?)\n";
  }
  if (merged) return 0;
  return failed.empty() && !merge_failed ? kExitInProgress : kExitFailed;
}

const CommandRegistrar kRegistrar(56, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<StatusArgs>();
  CLI::App* sub = app.add_subcommand(
      "status",
      "State of a `motomu submit` directory: shards done of N, pending, running, failed, report "
      "(exit 0 merged, 3 not yet, 4 failed)");
  sub->add_option("dir", args->dir, "The --out directory of `motomu submit`")->required();
  return [args]() { return status(*args); };
});

}  // namespace
}  // namespace motomu::cli
