#pragma once
/// @file registry.hpp
/// Every estimator type motomu ships, assembled in one registry: ekf-paper and ekf (ekf/), mhe
/// and full-information (mhe/), fused and aligned (wrappers/), and the simplified MF fit of
/// `model: {simplified_mf: fit}` (identification/). Link motomu::estimators to build any of them
/// from a config without the harness.
#include <string>
#include <vector>

#include "motomu/estimation/estimator_factory.hpp"

namespace motomu {
/// The shipped estimator used when none is named (`motomu estimate` without --estimator or
/// --config, Python `Estimator.shipped()`): benchmarks/estimators/recommended.yaml.
inline constexpr const char* kDefaultEstimator = "recommended";
/// The registry with every estimator type motomu ships (ekf-paper, ekf, mhe,
/// full-information, aligned, fused), with the identification's simplified MF fit installed
/// for `model: {simplified_mf: fit}`.
const EstimatorRegistry& estimatorRegistry();
/// Path of a shipped estimator config by name: benchmarks/estimators/NAME.yaml. Throws
/// InputError listing the available names when it does not exist.
std::string estimatorConfigPath(const std::string& name);
/// The names of the shipped configs (benchmarks/estimators/*.yaml without the extension),
/// sorted; no file is read.
std::vector<std::string> shippedEstimatorNames();
/// A shipped config with what `motomu estimators` lists.
struct ShippedEstimator {
  std::string name;         ///< file name without .yaml
  std::string type;         ///< its `type:`
  std::string description;  ///< its one-line `description:` ("" when it has none)
  std::string path;         ///< the file
};
/// Every shipped config sorted by name, with its type and description.
/// @throws InputError naming the file, line and key for a config that cannot be read, or
///   whose `type` or `description` is not a string.
std::vector<ShippedEstimator> shippedEstimators();
/// estimatorConfigPath(kDefaultEstimator). Throws InputError naming the missing file, saying
/// that no estimator was named and the default is not installed, with the available names.
std::string defaultEstimatorConfigPath();
}  // namespace motomu
