#pragma once
/// @file results.hpp
/// Plain value types that flow from the cases to the report: what a run is about (RunInfo),
/// which cases it has (CaseSpec), and what each case produced (CaseResult), with a lossless
/// JSON form (doubles round-trip exactly) used by worker pipes, shard files and `motomu merge`.

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "motomu/harness/metrics.hpp"

namespace motomu::harness {

/// What the report needs to know about a scenario, independent of the scenario file.
struct ScenarioInfo {
  std::string file;
  std::string name;
  long long base_seed = 0;  ///< seed_k = base_seed + k
  double duration_s = 0.0;
  std::vector<double> step_times;   ///< friction steps (changes of lambda_mux), ascending
  std::vector<double> step_lambda;  ///< lambda_mux after each step
  double initial_lambda = 1.0;
  /// Which windows of the scenario's runs are scored (element 0 the initial window, j step j):
  /// scoredWindows(step_times, 0, duration_s), the rule of computeRunMetrics (kMinWindowS).
  std::vector<bool> scoredWindowFlags() const { return scoredWindows(step_times, 0.0, duration_s); }
  /// The steps scored (a step less than kMinWindowS before the next one or the end is not).
  int scoredSteps() const;
};

/// A mu-kappa curve of one tyre at one load and road scaling (Fig. 1 of the paper).
struct TyreCurve {
  std::string tyre;  ///< "front" or "rear"
  double fz = 0.0;   ///< N
  double lambda_mux = 1.0;
  std::vector<double> kappa, mu;  ///< mu = F_x / F_z
};

/// Everything the summary, tables and figures need besides the case results; written at the
/// head of every shard file so that `motomu merge` needs no scenario or estimator file.
struct RunInfo {
  std::string suite_name, suite_file;
  std::vector<std::string> estimator_names, estimator_types;
  /// Per estimator (EstimatorTraits): false for an offline reference such as full-information.
  std::vector<bool> estimator_real_time;
  /// Per estimator: replay cost relative to an EKF (for the task order only).
  std::vector<double> estimator_costs;
  std::vector<ScenarioInfo> scenarios;
  std::vector<double> excitations;  ///< the sweep grid, then the reference if not on it
  int sweep_size = 0;               ///< excitations[0 .. sweep_size) is the grid
  int reference_index = 0;          ///< index of the reference excitation in excitations
  int seeds = 0;
  double band = 0.10, rmse_skip_s = 1.0, required_fraction = 0.95, trace_rate_hz = 100.0;
  /// The suite's `estimator_bike` ("scenario" | "estimator"; shards without it: "estimator").
  std::string estimator_bike = "scenario";
  /// The suite's `random_start_phase` (shards without it: false).
  bool random_start_phase = false;
  std::vector<TyreCurve> tyre_curves;
  /// Content hash (FNV-1a 64, hex) of every input file, by absolute path: the suite, each
  /// scenario with its bike, tyre and torque files, each estimator config and the files it
  /// names. `merge` refuses shards whose hashes differ (inputs edited between shards).
  std::map<std::string, std::string> input_hashes;

  int caseCount() const;
  nlohmann::json toJson() const;
  static RunInfo fromJson(const nlohmann::json& j);
};

/// One case: one estimator replayed on the log of one (scenario, seed, excitation).
struct CaseSpec {
  int id = 0;
  int scenario = 0;
  int excitation_index = 0;
  int seed_index = 0;
  int estimator = 0;
  double excitation = 0.0;
  long long seed = 0;
  bool trace = false;  ///< export the trace (first scenario, first seed, reference excitation)
  int group = 0;       ///< the simulation shared by all estimators of (scenario, exc., seed)
};

/// Cases in id order: for scenario, for excitation, for seed, for estimator (the estimator
/// varies fastest, so the cases of one simulation are consecutive: group = id / estimators).
std::vector<CaseSpec> enumerateCases(const RunInfo& info);

/// One row of an exported trace.
struct TraceRow {
  double t = 0, mu_true = 0, mu_hat = 0, mu_sigma = 0, mu1 = 0, mu2 = 0, T1 = 0, T2 = 0;
  double lambda_mux = 0, excitation = 0;  ///< excitation achieved in the current segment
  /// Estimated slip stiffness scales k_1, k_2 and their stds (NaN when not estimated; one
  /// shared k is written to both) and the plant's LKX of both tyres (the truth of k when the
  /// estimators' .tir files carry LKX = 1).
  double k1 = NAN, k2 = NAN, k1_sigma = NAN, k2_sigma = NAN, lkx1 = NAN, lkx2 = NAN;
};

/// The slip stiffness an estimator ended a run with (count 0: not estimated).
struct StiffnessResult {
  int count = 0;                     ///< 0, 1 (shared k) or 2 (k_1, k_2)
  double k[2] = {NAN, NAN};          ///< final k_1, k_2 (shared: both)
  double sigma[2] = {NAN, NAN};      ///< their final stds
  bool learned = false;              ///< Estimate::stiffness_learned at the end
  double plant_lkx[2] = {NAN, NAN};  ///< the plant tyres' LKX at the end of the run
};

/// What a case produced. A failed case (simulation error such as a wheelie, estimator
/// exception, worker crash) keeps its message and counts as not converged for every step.
struct CaseResult {
  int id = 0;
  std::string estimator;  ///< display name (redundant with the spec; checked on merge)
  bool ok = false;
  std::string message;  ///< failure reason (empty when ok)
  RunMetrics metrics;
  StiffnessResult stiffness;  ///< final slip stiffness estimate (count 0: not estimated)
  double simulated_s = 0.0;   ///< simulated seconds replayed
  double compute_s = 0.0;     ///< sum of the update wall times
  double replay_s = 0.0;      ///< wall time of the whole replay (build + updates + metrics)
  /// Wall time of the simulation this case's worker ran for it (0 when it reused the
  /// simulation of another case of the same group).
  double simulation_s = 0.0;
  LogHistogram update_us;
  LogHistogram solve_us;  ///< the updates that report iterations > 0 (solver ran)
  IntHistogram iterations;
  std::map<std::string, long> statuses;     ///< EstimateStatus word -> count
  std::vector<double> achieved_excitation;  ///< per torque segment, from the simulation
  std::vector<TraceRow> trace;              ///< only for spec.trace
};

nlohmann::json toJson(const CaseResult& r);
CaseResult caseResultFromJson(const nlohmann::json& j);

/// Shard file: line 1 {"run": RunInfo, "shard": [K, N], "cases": [ids]}, then one CaseResult
/// per line (JSON Lines). Written to DIR/cases/shard-K-of-N.jsonl.
std::string shardFileName(int k, int n);
void writeShardFile(const std::string& path, const RunInfo& info, int k, int n,
                    const std::vector<int>& case_ids, const std::vector<CaseResult>& results,
                    double wall_time_s);
struct ShardFile {
  RunInfo info;
  int k = 1, n = 1;
  std::vector<int> case_ids;  ///< the ids this shard was asked to run
  std::vector<CaseResult> results;
  double wall_time_s = 0.0;
};
ShardFile readShardFile(const std::string& path);

/// Which cases shard K of N runs: whole simulation groups, group g goes to shard (g mod N) + 1.
bool inShard(const CaseSpec& c, int k, int n);

}  // namespace motomu::harness
