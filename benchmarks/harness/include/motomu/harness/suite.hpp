#pragma once
/// @file suite.hpp
/// A benchmark suite: which scenarios, which estimators, which excitations and seeds, and the
/// metric settings. Read strictly from YAML (unknown keys and bad values are InputErrors naming
/// file, line and key). Format in docs/harness.md; the default suite is
/// benchmarks/suites/paper.yaml.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motomu/harness/metrics.hpp"

namespace motomu::harness {

/// One estimator of a suite: a shipped config by name, a shipped config with overrides
/// (`{use: NAME, name, model, options}`), or an inline config mapping.
struct EstimatorSpec {
  std::string name;    ///< display name, unique within the suite
  std::string type;    ///< estimator type (ekf-paper, ekf, mhe, full-information, aligned, fused)
  YAML::Node config;   ///< the whole estimator config (type/name/model/options)
  std::string file;    ///< the file the config is in (relative paths resolve against it)
  std::string prefix;  ///< key path of the config inside `file` ("" for a whole file)
  /// For `use:` entries: where the overrides are (named in build errors); file empty otherwise.
  std::string overrides_file;
  int overrides_line = 0;
  std::string overrides_key;
};

/// What a scenario of a suite is for when estimators are tuned (`motomu tune`): training data,
/// held-out test data, or both (then training and test differ by seed, see Suite::part).
enum class ScenarioRole { kBoth, kTrain, kTest };
const char* toString(ScenarioRole role);

/// Which bike the estimators model in a suite's cases: each scenario's own bike file (unless an
/// estimator config names `model.bike`), or what the estimator config says (default: the
/// shipped sport tourer, whatever the scenario rides).
enum class EstimatorBike { kScenario, kEstimator };
const char* toString(EstimatorBike bike);

/// Which part of a suite to run: everything (the suite's seeds on every scenario), the training
/// part or the held-out test part.
enum class SuitePart { kAll, kTrain, kTest };

/// The `tuning:` block of a suite: the budget every estimator gets from `motomu tune`, and which
/// options are searched (per estimator display name; "KEY" or "KEY=LO:HI" for an explicit
/// search range inside the range the estimator's options accept).
struct TuningPlan {
  int evaluations = 60;             ///< objective evaluations per estimator
  std::string algorithm = "sbplx";  ///< sbplx | bobyqa | neldermead | direct | crs2
  double safety_weight = 0.0;       ///< weight of the over-estimation term of the objective
  std::vector<std::pair<std::string, std::vector<std::string>>> params;  ///< estimator -> keys
};

struct Suite {
  std::string name;
  std::string file;                    ///< the suite file (empty when built in code)
  std::vector<std::string> scenarios;  ///< scenario files (absolute or relative to cwd)
  /// Per entry of `scenarios`: the variant's overrides merged into the file (`{file, name,
  /// set}` entries; `name` included), or a null node for a plain file.
  std::vector<YAML::Node> scenario_overrides;
  /// Role of each scenario (parallel to `scenarios`; default kBoth).
  std::vector<ScenarioRole> scenario_roles;
  /// Held-out seeds of the test part: seed_k with k = seeds ... seeds + holdout_seeds - 1, so
  /// they never coincide with a training seed (0 = no held-out seeds).
  int holdout_seeds = 0;
  /// Added to k in seed_k = base_seed + seed_offset + k (set by part(kTest)).
  int seed_offset = 0;
  std::optional<TuningPlan> tuning;  ///< the `tuning:` block, if any
  std::vector<EstimatorSpec> estimators;
  double reference_excitation = 0.8;
  std::vector<double> sweep;  ///< ascending, unique grid of excitation intensities
  int seeds = 20;             ///< Monte-Carlo seeds: seed_k = base_seed + k, k = 0..seeds-1
  std::optional<long long> base_seed;  ///< default: each scenario's own seed
  std::optional<double> duration_s;    ///< overrides each scenario's duration when set
  MetricOptions metrics;               ///< band, rmse_skip_s
  double required_fraction = 0.95;     ///< for the excitation threshold
  double trace_rate_hz = 100.0;        ///< decimation of the exported reference traces
  /// `estimator_bike: scenario | estimator` (default scenario).
  EstimatorBike estimator_bike = EstimatorBike::kScenario;
  /// `random_start_phase` (default false): every case starts the sawtooth after a lead-in of
  /// randomStartDelay(seed, segment, step), each ramp aiming at the lowest friction it meets
  /// (RampFriction::kLowest); the friction schedule stays the scenario's. Needs sawtooth
  /// scenarios.
  bool random_start_phase = false;
  std::map<std::string, int> lines;  ///< line of each top-level key in `file` (for errors)

  /// Line of top-level key `key` in `file`, 0 if absent.
  int lineOf(const std::string& key) const;

  /// Reads and validates a suite file. Named estimators resolve through
  /// estimatorConfigPath(NAME). `name` names the output directory results/NAME: letters,
  /// digits, '_', '-' and '.', not starting with '.'. Estimator configs are not built here (see
  /// validateEstimators).
  static Suite fromFile(const std::string& path);
  /// The default sweep grid 0.30, 0.35, ..., 0.95.
  static std::vector<double> defaultSweep();

  /// The smoke profile: 2 seeds, sweep {0.4, 0.6, 0.8}.
  void applyQuick();
  /// Overrides the number of seeds (>= 1).
  void setSeeds(int n);

  /// Excitation points to simulate: the sweep grid, plus the reference excitation appended
  /// when it is not a grid value (|e - ref| > 1e-9).
  std::vector<double> excitations() const;
  /// Index of the reference excitation in excitations().
  int referenceIndex() const;
  /// Whether excitations()[i] is a sweep grid value (the appended reference is not).
  bool onGrid(int excitation_index) const;

  /// The training part (scenarios of role train or both, seeds 0 .. seeds - 1), the held-out
  /// test part (scenarios of role test or both, seeds seeds .. seeds + holdout_seeds - 1) or
  /// the whole suite (every scenario, seeds 0 .. seeds - 1). Throws InputError (naming the
  /// suite file) when the part is empty: no scenario of that role, or no held-out seeds for a
  /// test part made only of role-both scenarios.
  Suite part(SuitePart which) const;

  /// Builds every estimator once, so that bad options fail before any case runs.
  void validateEstimators() const;
};

/// The sawtooth's start delay of a case with seed `seed` under `random_start_phase`: a whole
/// number of plant steps, uniform over one drive + brake period,
///   delay = (splitmix64(seed XOR c) mod n) h,   n = round(2 segment / h),
/// (c a fixed constant, so the delay is not the sensor noise's stream): the same seed always
/// gives the same delay. @throws std::invalid_argument unless segment > 0 and step > 0.
double randomStartDelay(long long seed, double segment, double step);

/// Generates from, from + step, ... <= to (+1e-9), each rounded to 1e-9.
std::vector<double> gridRange(double from, double to, double step);

/// The estimator config that holds the model and options: `config` itself, or for a wrapper
/// (fused, aligned) with an inline inner estimator mapping (with `type`), that inner config
/// (innermost first). A node sharing `config`'s data (a suite's `{use: NAME, options: ...}`
/// overrides and a tuner's parameters go there).
YAML::Node innermostEstimatorConfig(const YAML::Node& config);

}  // namespace motomu::harness
