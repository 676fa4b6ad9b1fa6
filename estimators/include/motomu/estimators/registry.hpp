#pragma once
/// @file registry.hpp
/// Every estimator type motomu ships, assembled in one registry: ekf-paper and ekf (ekf/), mhe
/// and full-information (mhe/), fused and aligned (wrappers/). Link motomu::estimators to build
/// any of them from a config without the harness.
#include <string>

#include "motomu/estimation/estimator_factory.hpp"

namespace motomu {
/// The registry with every estimator type motomu ships.
const EstimatorRegistry& estimatorRegistry();
/// Path of a shipped estimator config by name: benchmarks/estimators/NAME.yaml. Throws
/// InputError listing the available names when it does not exist.
std::string estimatorConfigPath(const std::string& name);
}  // namespace motomu
