/// @file registry.cpp
#include "motomu/estimators/registry.hpp"

#include <filesystem>

#include "motomu/core/error.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/identification/bike_simplified_fit.hpp"
#include "motomu/mhe/register.hpp"
#include "motomu/mhe/two_timescale.hpp"
#include "motomu/wrappers/aligned_estimator.hpp"
#include "motomu/wrappers/fused_estimator.hpp"

namespace motomu {

const EstimatorRegistry& estimatorRegistry() {
  static const EstimatorRegistry registry = [] {
    EstimatorRegistry r;
    ekf::registerEstimators(r);
    mhe::registerEstimators(r);
    fusion::registerEstimators(r);
    registerAlignedEstimator(r);
    mhe::registerTwoTimescaleEstimator(r);
    // `model: {simplified_mf: fit}`: the identification's fit, once per bike and tyres.
    r.setSimplifiedMfFitter(identification::cachedSimplifiedMfFitter());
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

std::string defaultEstimatorConfigPath() {
  try {
    return estimatorConfigPath(kDefaultEstimator);
  } catch (const InputError& e) {
    // e.what() is "FILE: what": keep the file, say why this name was looked for.
    const std::string what = std::string(e.what()).substr(e.file().size() + 2);
    throw InputError(e.file(), 0, "",
                     std::string("no estimator was named, and the default estimator '") +
                         kDefaultEstimator + "' is not installed (" + what + ")");
  }
}

}  // namespace motomu
