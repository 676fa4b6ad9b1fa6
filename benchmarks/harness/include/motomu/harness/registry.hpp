#pragma once
/// @file registry.hpp
#include <string>

#include "motomu/models/estimator_factory.hpp"

namespace motomu::harness {
/// The registry with every estimator type motomu ships (ekf-paper, ekf, mhe,
/// full-information, aligned, fused).
const EstimatorRegistry& estimatorRegistry();
/// Path of a shipped estimator config by name: benchmarks/estimators/NAME.yaml. Throws
/// InputError listing the available names when it does not exist.
std::string estimatorConfigPath(const std::string& name);
}  // namespace motomu::harness
