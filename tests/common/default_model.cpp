/// @file default_model.cpp
#include "default_model.hpp"

#include <yaml-cpp/yaml.h>

#include "motomu/core/config.hpp"

namespace motomu::test_support {

const EstimatorModel& defaultModel() {
  static const EstimatorModel m =
      EstimatorModel::fromConfig(ConfigMap(YAML::Load("simplified_mf: {}"), "<test>"));
  return m;
}

const EstimatorModel& perWheelModel() {
  static const EstimatorModel m = EstimatorModel::fromConfig(
      ConfigMap(YAML::Load("{simplified_mf: {}, same_tyres: false}"), "<test>"));
  return m;
}

}  // namespace motomu::test_support
