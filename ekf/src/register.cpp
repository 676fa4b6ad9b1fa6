/// @file register.cpp
/// Registers the friction EKFs with the estimator factory.
#include "motomu/ekf/register.hpp"

#include <memory>

#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/options.hpp"

namespace motomu::ekf {

void registerEstimators(EstimatorRegistry& registry) {
  registry.add(
      "ekf-paper",
      [](const EstimatorModel& model, const ConfigMap& options) {
        return std::make_unique<PaperEkf>(model,
                                          EkfOptions::fromConfig(options, EkfVariant::kSwitching));
      },
      EkfOptions::numericOptions(EkfVariant::kSwitching));
  registry.add(
      "ekf",
      [](const EstimatorModel& model, const ConfigMap& options) {
        return makeJointEkf(model, EkfOptions::fromConfig(options, EkfVariant::kJoint));
      },
      EkfOptions::numericOptions(EkfVariant::kJoint));
}

}  // namespace motomu::ekf
