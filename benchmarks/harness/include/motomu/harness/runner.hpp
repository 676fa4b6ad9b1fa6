#pragma once
/// @file runner.hpp
/// Runs a suite: cases -> worker processes -> results -> report. One simulation per
/// (scenario, excitation, seed) is shared by every estimator (identical noise); each estimator
/// replays that log sample by sample. A case's result depends only on its inputs, so results
/// are identical for any number of workers and any order (apart from wall-clock timing).

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "motomu/harness/results.hpp"
#include "motomu/harness/suite.hpp"

namespace motomu {
struct Scenario;
}
namespace motomu::fusion {
class FusedEstimator;
}
namespace motomu::wetness {
struct WetnessEstimate;
}

namespace motomu::harness {

/// A unit of work for a worker: cases of one simulation group (one simulation, several
/// estimators). `cost` orders the dispatch (longest first).
struct Task {
  std::vector<int> case_ids;
  double cost = 0.0;
};

/// Executes the cases of one task (all from the same simulation group) and returns one result
/// per case in the same order. Must not throw for case failures (those are failed results).
using TaskFunction = std::function<std::vector<CaseResult>(const std::vector<CaseSpec>&)>;
/// Called after each finished task with (cases done, cases total).
using ProgressFunction = std::function<void(int, int)>;
/// Asked by a run whether to stop now (true: stop). Called only in the process and on the
/// thread that started the run (never in a worker): at least every kCancelPollMs while workers
/// compute; in process (jobs = 0) before every task and case, and during a replay between two
/// samples once kCancelPollMs have passed since the last call. An empty function: the run is
/// never cancelled.
using CancelFunction = std::function<bool()>;
/// Longest time between two calls of a CancelFunction [ms] (while workers compute, and between
/// the samples of an in-process replay; a single sample or simulation is not interrupted).
constexpr int kCancelPollMs = 50;

/// A run stopped because its CancelFunction returned true. Every worker process has been
/// killed and reaped; runSuite has written nothing of the run's report.
class RunCancelled : public std::runtime_error {
 public:
  RunCancelled() : std::runtime_error("run cancelled") {}
};

/// Runs `tasks` in `jobs` forked worker processes (jobs = 0: in this process), dispatching
/// longest first to whichever worker is free. A worker that dies (signal, exit) turns the cases
/// of its task into failed results naming the signal, and is replaced. Results are returned
/// sorted by case id.
///
/// Signals: without `cancelled`, SIGINT/SIGTERM/SIGHUP to the parent are forwarded to the
/// workers and the parent then dies of the signal (the CLI). With `cancelled`, the caller keeps
/// its own signal handlers (the function is how they stop the run, e.g. Python's
/// KeyboardInterrupt); the workers still die with the parent (PR_SET_PDEATHSIG).
/// @throws RunCancelled when `cancelled` returns true: the workers are killed (SIGKILL) and
///   reaped first. On any other exception the workers are killed and reaped as well.
std::vector<CaseResult> runTasks(const std::vector<CaseSpec>& cases, std::vector<Task> tasks,
                                 const TaskFunction& fn, int jobs,
                                 const ProgressFunction& progress = {},
                                 const CancelFunction& cancelled = {});

/// Relative cost of one replay of an estimator type, used only to order the dispatch (heavy
/// tasks first, so the cheap ones fill the gaps at the end): types starting with "mhe" 50,
/// everything else 1. Measured costs are in the summary (compute_s).
double estimatorCostWeight(const std::string& type);
/// The cost of estimator `estimator` of the run: its EstimatorTraits::relative_cost when the
/// run recorded it (mhe 50, full-information 2000, a fused one its inner's), else by type.
double estimatorCostWeight(const RunInfo& info, int estimator);

/// Splits the cases into tasks: per simulation group one task per heavy estimator (weight > 1);
/// the light estimators join the group's first heavy task (one simulation per group in the
/// common case of one MHE), or form one task together when the group has no heavy estimator.
std::vector<Task> makeTasks(const RunInfo& info, const std::vector<CaseSpec>& cases);

/// The loaded suite: its RunInfo and the scenarios (excitation and seed set per case).
class SuiteRunner {
 public:
  explicit SuiteRunner(const Suite& suite);
  ~SuiteRunner();
  const RunInfo& info() const { return info_; }
  const Suite& suite() const { return suite_; }
  /// Runs the cases of one task (the TaskFunction of the real suite). Keeps the last group's
  /// log, so that consecutive tasks of one group simulate once, and the noise-free truth of
  /// the last (scenario, excitation), so that another seed costs only resample() (bit-identical
  /// to simulate(); simulate() itself when !resamplingIsExact).
  std::vector<CaseResult> runTask(const std::vector<CaseSpec>& cases);
  /// Simulates the noise-free truth of every (scenario, excitation) now and keeps all of them,
  /// so that workers forked afterwards (runTasks) share them and every case costs only
  /// resample() and the replay (used by `motomu tune`, which replays the same cases many times).
  void precomputeTruths();
  /// Asked before each case and, during a replay, between two samples every kCancelPollMs by
  /// the following runTask calls in this process; true throws RunCancelled out of runTask. Set it
  /// only where runTask runs in the process that owns the function (jobs = 0).
  void setCancel(CancelFunction cancelled) { cancelled_ = std::move(cancelled); }
  /// Replaces the config of estimator `index` (suite order) for the following runTask calls.
  /// @throws std::out_of_range for a bad index.
  void setEstimatorConfig(int index, const YAML::Node& config);
  /// The scenario a case simulates: the suite's scenario with the case's excitation and seed
  /// and, with random_start_phase, the sawtooth's start delay of the seed
  /// (randomStartDelay) and ramps aimed at their lowest friction.
  Scenario caseScenario(const CaseSpec& c) const;

 private:
  struct Cache;
  // runTask's steps (runner.cpp).
  double simulateGroup(const CaseSpec& first);
  double updateInformationBound(const CaseSpec& first);
  const std::vector<wetness::WetnessEstimate>* wetnessWindows(const fusion::FusedEstimator& fused,
                                                              const CaseSpec& first,
                                                              const std::vector<double>& t);
  void replayCase(const CaseSpec& c, const CaseSpec& first, CaseResult& r);
  Suite suite_;
  RunInfo info_;
  std::vector<Scenario> scenarios_;
  std::unique_ptr<Cache> cache_;
  CancelFunction cancelled_;
};

struct RunOptions {
  std::string out_dir;
  int jobs = 1;     ///< worker processes (0: in-process, for debugging)
  int shard_k = 1;  ///< run shard K of N (1-based)
  int shard_n = 1;
  bool progress = false;  ///< progress bar on stderr
  bool figures = true;
  std::string figure_format = "png";  ///< png | svg | pdf (FigureOptions::format)
  /// Stops the run when it returns true (runTasks: polled by the parent, never in a worker;
  /// in process between cases and every kCancelPollMs of a replay): runSuite then throws
  /// RunCancelled with every worker gone and nothing of the report written (the output
  /// directory keeps no report of an earlier run either). Empty: the CLI's signal forwarding.
  CancelFunction cancelled;
};

struct RunOutput {
  RunInfo info;
  std::vector<CaseResult> results;  ///< sorted by case id (this shard's cases only)
  nlohmann::ordered_json summary;   ///< empty for a partial shard
  double wall_time_s = 0.0;
  std::vector<std::string> warnings;
  std::string shard_file;
};

/// Runs a suite (or one shard of it) and writes the outputs: always DIR/cases/shard-K-of-N.jsonl;
/// for a whole run (N = 1) also the report (summary.json, tables, traces, figures).
/// @throws RunCancelled when options.cancelled returns true before the outputs are written.
RunOutput runSuite(const Suite& suite, const RunOptions& options);

/// Combines the shard files found in DIR/cases/*.jsonl of every dir (or given directly as
/// files) into the outputs of one run in `out_dir`. Throws InputError when the shards belong
/// to different suites/settings, a case appears twice or a case is missing.
RunOutput mergeShards(const std::vector<std::string>& inputs, const std::string& out_dir,
                      bool figures = true, const std::string& figure_format = "png");

/// A progress bar on stderr ("\r[#####.....] 12/40 cases, 0:35 elapsed, ETA 1:10").
ProgressFunction stderrProgressBar();

}  // namespace motomu::harness
