/// @file registry.cpp
#include "motomu/harness/registry.hpp"

#include <filesystem>

#include "motomu/ekf/register.hpp"
#include "motomu/fusion/fused_estimator.hpp"
#include "motomu/mhe/register.hpp"
#include "motomu/mhe/two_timescale.hpp"
#include "motomu/models/aligned_estimator.hpp"
#include "motomu/models/error.hpp"

namespace motomu::harness {

const EstimatorRegistry& estimatorRegistry() {
  static const EstimatorRegistry registry = [] {
    EstimatorRegistry r;
    ekf::registerEstimators(r);
    mhe::registerEstimators(r);
    fusion::registerEstimators(r);
    registerAlignedEstimator(r);
    mhe::registerTwoTimescaleEstimator(r);
    return r;
  }();
  return registry;
}

std::string estimatorConfigPath(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(dataPath("benchmarks/estimators"));
  const fs::path file = dir / (name + ".yaml");
  if (fs::exists(file)) return file.string();
  std::string available;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml") {
        if (!available.empty()) available += ", ";
        available += entry.path().stem().string();
      }
    }
  }
  throw InputError(file.string(), 0, "",
                   "no estimator named '" + name +
                       "' (available: " + (available.empty() ? "none" : available) + ")");
}

}  // namespace motomu::harness
