#pragma once
/// @file estimator_factory.hpp
/// Builds estimators by `type:` from a config node. Components register their types (ekf
/// registers "ekf-paper" and "ekf", mhe registers "mhe"); the harness assembles the registry,
/// so lower layers never include upper ones.
///
/// Estimator config file format:
///   type: ekf-paper          # required
///   name: my-ekf             # optional display name (default: type)
///   model: {...}             # optional, EstimatorModel (bike, tyres, simplified MF)
///   options: {...}           # type-specific options struct, strict

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "motomu/models/data_dir.hpp"
#include "motomu/models/estimator.hpp"
#include "motomu/models/estimator_model.hpp"
#include "motomu/models/estimator_options.hpp"
#include "motomu/models/motorcycle.hpp"
#include "motomu/models/tyre.hpp"

namespace motomu {

class ConfigMap;

/// What the harness needs to know about an estimator type besides how to build it.
struct EstimatorTraits {
  /// False for an offline reference (e.g. full-information): it is not meant to run on the
  /// bike; reports mark it and its update times are no real-time figures.
  bool real_time = true;
  /// Replay cost relative to an EKF (1), for scheduling the cases of a suite over workers.
  double relative_cost = 1.0;
};

/// What the caller of EstimatorRegistry::build knows about the vehicle the estimator runs on.
struct BuildContext {
  /// The bike file of the vehicle (a suite case: its scenario's bike). When set, the model's
  /// bike unless the config names one (`model.bike`); empty: the config's `model.bike` or the
  /// shipped sport tourer.
  std::string bike_file;
};

class EstimatorRegistry {
 public:
  using Builder =
      std::function<std::unique_ptr<Estimator>(const EstimatorModel&, const ConfigMap& options)>;
  /// Registers `type`; `numeric_options` are its numeric option keys with their ranges (the
  /// table its reader validates with).
  void add(const std::string& type, Builder builder,
           std::vector<NumericOption> numeric_options = {}, EstimatorTraits traits = {});
  /// A type built from the whole config node, e.g. a wrapper whose config names another
  /// estimator config (`type: fused`, `inner: ...`); the builder reads and finishes the node
  /// itself (type and name included) and may build inner estimators with `registry`, passing
  /// `context` on.
  using CompositeBuilder = std::function<std::unique_ptr<Estimator>(
      const ConfigMap& config, const EstimatorRegistry& registry, const BuildContext& context)>;
  /// `traits_of` gives the traits of a composite config (e.g. those of its inner estimator).
  using CompositeTraits =
      std::function<EstimatorTraits(const ConfigMap& config, const EstimatorRegistry& registry)>;
  void addComposite(const std::string& type, CompositeBuilder builder,
                    CompositeTraits traits_of = nullptr);
  /// The traits of the estimator a whole config node describes (type, or a composite's).
  /// Throws InputError as build() for an unknown type.
  EstimatorTraits traits(const ConfigMap& config) const;
  std::vector<std::string> types() const;
  /// The numeric option keys of `type` with their valid ranges and scales (for tuners).
  /// @throws std::invalid_argument for an unregistered type.
  const std::vector<NumericOption>& numericOptions(const std::string& type) const;
  /// Builds from a whole estimator config node (type/name/model/options); `context` supplies
  /// what the config leaves out (the bike). Throws InputError.
  std::unique_ptr<Estimator> build(const ConfigMap& config, const BuildContext& context = {}) const;
  /// Loads an estimator config file and builds it.
  std::unique_ptr<Estimator> buildFromFile(const std::string& path) const;

 private:
  std::map<std::string, Builder> builders_;
  std::map<std::string, CompositeBuilder> composites_;
  std::map<std::string, std::vector<NumericOption>> numeric_options_;
  std::map<std::string, EstimatorTraits> traits_;
  std::map<std::string, CompositeTraits> composite_traits_;
};

/// The config node of a wrapper's inner estimator (key `key`, default `inner`; the
/// two-timescale wrapper's is `fast`): a shipped estimator's name, a .yaml path (relative to
/// the config file) or an inline mapping, or {use: NAME, model: {...}, options: {...}} (a
/// shipped config with those keys overridden).
/// @throws InputError naming file and key when it is missing or names no file.
ConfigMap innerEstimatorConfig(const ConfigMap& config, const std::string& key = "inner");

}  // namespace motomu
