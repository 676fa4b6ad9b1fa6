#pragma once
/// @file registry.hpp
#include <string>

#include "motomu/models/estimator_factory.hpp"

namespace motomu::harness {
/// The shipped estimator used when none is named (`motomu estimate` without --estimator or
/// --config, Python `Estimator.shipped()`): benchmarks/estimators/recommended.yaml.
inline constexpr const char* kDefaultEstimator = "recommended";
/// The registry with every estimator type motomu ships (ekf-paper, ekf, mhe,
/// full-information, aligned, fused), with the
/// identification's simplified MF fit installed for `model: {simplified_mf: fit}`.
const EstimatorRegistry& estimatorRegistry();
/// Path of a shipped estimator config by name: benchmarks/estimators/NAME.yaml. Throws
/// InputError listing the available names when it does not exist.
std::string estimatorConfigPath(const std::string& name);
/// estimatorConfigPath(kDefaultEstimator). Throws InputError naming the missing file, saying
/// that no estimator was named and the default is not installed, with the available names.
std::string defaultEstimatorConfigPath();
}  // namespace motomu::harness
