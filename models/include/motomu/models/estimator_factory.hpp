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

#include "motomu/models/config.hpp"
#include "motomu/models/estimator.hpp"
#include "motomu/models/motorcycle.hpp"
#include "motomu/models/tyre.hpp"

namespace motomu {

/// The model an estimator works with (what it presumes about the bike and tyres).
struct EstimatorModel {
  BikeParameters bike;  ///< default: data/bikes/sport_tourer.yaml
  SimplifiedMf front;   ///< from the front tyre file
  SimplifiedMf rear;    ///< from the rear tyre file
  double v_min = 1.0;   ///< m/s, slip denominator floor

  /// Keys: bike (path), front_tyre (path), rear_tyre (path), same_tyres (bool, default true:
  /// the paper presumes equal characteristics, both use the rear tyre's simplified MF),
  /// simplified_mf {stiffness_law: full|linear|proportional, sign_dependent_curvature: bool},
  /// v_min. Paths relative to the config file.
  static EstimatorModel fromConfig(const ConfigMap& map);
  static EstimatorModel defaults();
};

/// Absolute path of a shipped file relative to the repository root, e.g.
/// dataPath("data/bikes/sport_tourer.yaml").
std::string dataPath(const std::string& relative);

class EstimatorRegistry {
 public:
  using Builder =
      std::function<std::unique_ptr<Estimator>(const EstimatorModel&, const ConfigMap& options)>;
  void add(const std::string& type, Builder builder);
  std::vector<std::string> types() const;
  /// Builds from a whole estimator config node (type/name/model/options). Throws InputError.
  std::unique_ptr<Estimator> build(const ConfigMap& config) const;
  /// Loads an estimator config file and builds it.
  std::unique_ptr<Estimator> buildFromFile(const std::string& path) const;

 private:
  std::map<std::string, Builder> builders_;
};

}  // namespace motomu
