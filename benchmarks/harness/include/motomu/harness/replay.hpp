#pragma once
/// @file replay.hpp
/// One estimator over a recorded log, as `motomu estimate`, `motomu compare` and Python's
/// `Estimator`/`compare` do it: the estimator built from a config file (with the user's bike
/// and tyre files), then the log replayed sample by sample, a fused estimator fed the log's
/// road-condition reports on their rows.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/log/log.hpp"

namespace motomu::harness {

/// An estimator built from a config file, with what a report says about it.
struct LoadedEstimator {
  std::unique_ptr<Estimator> estimator;
  std::string name;         ///< the config's `name:`, else its type
  std::string config_path;  ///< the file it was built from
  int name_line = 0;        ///< line of the config's `name:` key (0: none)
  EstimatorTraits traits;   ///< real-time or offline, relative replay cost
  /// Every model built (a composite's inner ones included), each distinct one once, in the
  /// order built.
  std::vector<EstimatorModel> models;
};

/// Builds the estimator of the config file `path` with the shipped registry; `replace`
/// replaces the bike and tyre files of its model (BuildContext::replace).
/// @throws InputError naming file, line and key for a bad or missing config or model file.
LoadedEstimator loadEstimator(const std::string& path, const ModelFiles& replace = {});

/// loadEstimator for a config already in memory (Python `Estimator.from_dict`): `config` the
/// whole estimator config node, `file` the name its InputErrors give and relative to which its
/// paths resolve (a path, or a label such as "<dict>": paths then relative to the working
/// directory). The same reader, checks and messages as a file; loadEstimator(path) is this on
/// loadYamlFile(path). @throws InputError naming `file`, the line (0 for a node built in
/// code) and the key path.
LoadedEstimator loadEstimatorConfig(const YAML::Node& config, const std::string& file,
                                    const ModelFiles& replace = {});

/// The config path of `motomu estimate`'s choice: `config` when given, else the shipped
/// config `name` (benchmarks/estimators/NAME.yaml), else the shipped default
/// (kDefaultEstimator).
/// @throws InputError (key --estimator/--config) when the default is not installed, or
///   listing the shipped names for an unknown `name`.
std::string estimatorConfigFor(const std::string& name, const std::string& config);

/// A fused estimator without road-condition values would run unfused without a word and look
/// like a fused result: refused.
/// @throws InputError (file `log_file`, line 1 (its header), key wet_class; line 0 when
///   `log_file` is empty: a log in memory) when `estimator` is a fusion::FusedEstimator and
///   `log` has samples but no road-condition values.
void requireRoadConditions(const Estimator& estimator, const MeasurementLog& log,
                           const std::string& log_file);

/// Called with the row and the estimate of every sample, in row order.
using EstimateSink = std::function<void(std::size_t row, const Estimate& estimate)>;

/// Replays `log` through `estimator`: for every sample first the road-condition reports on
/// its row (MeasurementLog::conditions) when the estimator is a fused one
/// (fusion::FusedEstimator::observe; other estimators never see them), then
/// Estimator::update. Truth columns are never read.
void replayLog(Estimator& estimator, const MeasurementLog& log, const EstimateSink& sink);

}  // namespace motomu::harness
