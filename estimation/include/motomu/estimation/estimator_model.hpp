#pragma once
/// @file estimator_model.hpp
/// What an estimator presumes about the bike and its tyres. No YAML here: the config reader
/// (`EstimatorModel::fromConfig`, estimator_factory.cpp) is parsing code.

#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

class ConfigMap;

/// The model an estimator works with (what it presumes about the bike and tyres).
struct EstimatorModel {
  BikeParameters bike;  ///< default: data/bikes/sport_tourer.yaml
  SimplifiedMf front;   ///< from the front tyre file
  SimplifiedMf rear;    ///< from the rear tyre file
  double v_min = 1.0;   ///< m/s, slip denominator floor

  /// Keys: bike (path), front_tyre (path), rear_tyre (path), same_tyres (bool, default true:
  /// the paper presumes equal characteristics, both use the rear tyre's simplified MF),
  /// simplified_mf {stiffness_law: full|linear|proportional, sign_dependent_curvature: bool},
  /// v_min; or, instead of the tyre keys, simplified_mf_file (path): the simplified MFs fitted
  /// by `motomu fit --simplified` (same_tyres and the coefficients from that file). Paths
  /// relative to the config file; without `bike`, `default_bike` (when not empty) or the
  /// shipped sport tourer.
  /// @throws InputError naming file, line and key for a bad value or file.
  static EstimatorModel fromConfig(const ConfigMap& map, const std::string& default_bike = "");
  /// The shipped bike and tyres (data/).
  static EstimatorModel defaults();
};

}  // namespace motomu
