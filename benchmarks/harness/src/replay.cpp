/// @file replay.cpp
/// Building an estimator from a config file and replaying a recorded log through it.
#include "motomu/harness/replay.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/wrappers/fused_estimator.hpp"

namespace motomu::harness {

LoadedEstimator loadEstimator(const std::string& path, const ModelFiles& replace) {
  return loadEstimatorConfig(loadYamlFile(path), path, replace);
}

LoadedEstimator loadEstimatorConfig(const YAML::Node& config, const std::string& path,
                                    const ModelFiles& replace) {
  LoadedEstimator loaded;
  BuildContext context;
  context.replace = replace;
  context.on_model = [&loaded](const EstimatorModel& m) {
    const std::string d = m.describe();
    for (const EstimatorModel& seen : loaded.models) {
      if (seen.describe() == d) return;
    }
    loaded.models.push_back(m);
  };
  loaded.traits = estimatorRegistry().traits(ConfigMap(config, path));
  loaded.estimator = estimatorRegistry().build(ConfigMap(config, path), context);
  loaded.name =
      config["name"] ? config["name"].as<std::string>() : std::string(loaded.estimator->name());
  loaded.config_path = path;
  if (config["name"]) loaded.name_line = config["name"].Mark().line + 1;
  return loaded;
}

std::string estimatorConfigFor(const std::string& name, const std::string& config) {
  if (!config.empty()) return config;
  if (!name.empty()) return estimatorConfigPath(name);
  try {
    return defaultEstimatorConfigPath();
  } catch (const InputError& e) {
    // The same message, with the options that name an estimator as its key.
    const std::string what = std::string(e.what()).substr(e.file().size() + 2);
    throw InputError(e.file(), 0, "--estimator/--config", what);
  }
}

void requireRoadConditions(const Estimator& estimator, const MeasurementLog& log,
                           const std::string& log_file) {
  if (dynamic_cast<const fusion::FusedEstimator*>(&estimator) && log.conditions.empty() &&
      !log.samples.empty()) {
    throw InputError(log_file, log_file.empty() ? 0 : 1, "wet_class",
                     "a fused estimator needs the road-condition columns wet_class, "
                     "water_height_mm, wet_confidence with at least one value "
                     "(docs/fusion.md; `motomu simulate --wetness` writes them): expected "
                     "them, or an estimator that is not fused");
  }
}

void replayLog(Estimator& estimator, const MeasurementLog& log, const EstimateSink& sink) {
  auto* fused = dynamic_cast<fusion::FusedEstimator*>(&estimator);
  std::size_t next_condition = 0;
  for (std::size_t row = 0; row < log.samples.size(); ++row) {
    for (; next_condition < log.conditions.size() && log.conditions[next_condition].row == row;
         ++next_condition) {
      const ConditionSample& c = log.conditions[next_condition];
      if (fused)
        fused->observe(log.samples[row].t, c.wet_class, c.wet_confidence, c.wet_water_probability);
    }
    sink(row, estimator.update(log.samples[row]));
  }
}

}  // namespace motomu::harness
