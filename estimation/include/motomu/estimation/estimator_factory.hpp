#pragma once
/// @file estimator_factory.hpp
/// Builds estimators by `type:` from a config node. Components register their types: ekf
/// registers "ekf-paper" and "ekf", mhe "mhe" and "full-information" (offline), the wrappers
/// "aligned" (models) and "fused" (fusion), each built around an inner estimator config. The
/// harness assembles the registry, so lower layers never include upper ones.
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

#include "motomu/core/data_dir.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/estimator_options.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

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
  /// The user's bike and tyre files (`motomu estimate --bike/--front-tyre/--rear-tyre`, Python
  /// `Estimator.shipped(bike=...)`): they replace the config's `model.bike`, `front_tyre`,
  /// `rear_tyre` (and bike_file); a `simplified_mf_file` model is then fitted at construction
  /// instead (EstimatorModel::fromConfig). A composite passes them to its inner estimators.
  ModelFiles replace;
  /// Called with every model built (a composite's inner ones included), e.g. to report it.
  std::function<void(const EstimatorModel&)> on_model;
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
  /// Installs the routine of `model: {simplified_mf: fit}` (the harness registry installs the
  /// identification's cached fit); without one such a config is an InputError.
  void setSimplifiedMfFitter(SimplifiedMfFitter fitter) { fitter_ = std::move(fitter); }
  const SimplifiedMfFitter& simplifiedMfFitter() const { return fitter_; }
  /// The numeric option keys of `type` with their valid ranges and scales (for tuners).
  /// @throws std::invalid_argument for an unregistered type.
  const std::vector<NumericOption>& numericOptions(const std::string& type) const;
  /// Builds from a whole estimator config node (type/name/model/options); `context` supplies
  /// what the config leaves out (the bike). Throws InputError.
  std::unique_ptr<Estimator> build(const ConfigMap& config, const BuildContext& context = {}) const;
  /// Loads an estimator config file and builds it.
  std::unique_ptr<Estimator> buildFromFile(const std::string& path,
                                           const BuildContext& context = {}) const;

 private:
  std::map<std::string, Builder> builders_;
  std::map<std::string, CompositeBuilder> composites_;
  std::map<std::string, std::vector<NumericOption>> numeric_options_;
  std::map<std::string, EstimatorTraits> traits_;
  std::map<std::string, CompositeTraits> composite_traits_;
  SimplifiedMfFitter fitter_;
};

/// The config node of a wrapper's inner estimator (key `key`, default `inner`; the
/// two-timescale wrapper's is `fast`): a shipped estimator's name, a .yaml path (relative to
/// the config file) or an inline mapping, or {use: NAME, model: {...}, options: {...}} (a
/// shipped config with those keys overridden).
/// @throws InputError naming file and key when it is missing or names no file.
ConfigMap innerEstimatorConfig(const ConfigMap& config, const std::string& key = "inner");

}  // namespace motomu
