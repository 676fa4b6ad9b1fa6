/// @file register.cpp
/// Registers the moving-horizon estimator "mhe" and its offline full-information reference
/// "full-information" with the estimator factory.
#include "motomu/mhe/register.hpp"

#include <memory>

#include "motomu/mhe/full_information.hpp"
#include "motomu/mhe/mhe.hpp"

namespace motomu::mhe {

void registerEstimators(EstimatorRegistry& registry) {
  registry.add(
      "mhe",
      [](const EstimatorModel& model, const ConfigMap& options) {
        return std::make_unique<MheEstimator>(model, MheOptions::fromConfig(options));
      },
      MheOptions::numericOptions(), EstimatorTraits{true, 50.0});
  registry.add(
      "full-information",
      [](const EstimatorModel& model, const ConfigMap& options) {
        return std::make_unique<FullInformationEstimator>(
            model, FullInformationOptions::fromConfig(options));
      },
      FullInformationOptions::numericOptions(), EstimatorTraits{false, 2000.0});
}

}  // namespace motomu::mhe
