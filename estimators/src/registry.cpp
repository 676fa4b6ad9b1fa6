/// @file registry.cpp
#include "motomu/estimators/registry.hpp"

#include <algorithm>
#include <filesystem>

#include "motomu/core/config.hpp"
#include "motomu/core/data_dir.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/path_checks.hpp"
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

std::vector<std::string> shippedEstimatorNames() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(dataPath("benchmarks/estimators"));
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<ShippedEstimator> shippedEstimators() {
  std::vector<ShippedEstimator> out;
  for (const std::string& name : shippedEstimatorNames()) {
    ShippedEstimator e;
    e.name = name;
    e.path = dataPath("benchmarks/estimators/" + name + ".yaml");
    const ConfigMap config(loadYamlFile(e.path), e.path);
    e.type = config.string("type");
    e.description = config.string("description", "");
    out.push_back(std::move(e));
  }
  return out;
}

std::string estimatorConfigPath(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(dataPath("benchmarks/estimators")) / (name + ".yaml");
  if (pathExists(file)) return file.string();
  std::string available;
  for (const std::string& n : shippedEstimatorNames()) {
    available += (available.empty() ? "" : ", ") + n;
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
