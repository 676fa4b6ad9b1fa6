/// @file estimator_factory.cpp
#include "motomu/models/estimator_factory.hpp"

#include <filesystem>
#include <stdexcept>

#include "motomu/models/config.hpp"

namespace motomu {

namespace {
SlipStiffnessLaw parseLaw(const std::string& s) {
  if (s == "full") return SlipStiffnessLaw::kFull;
  if (s == "linear") return SlipStiffnessLaw::kLinear;
  return SlipStiffnessLaw::kProportional;
}

MfTyre loadTyre(const ConfigMap& map, const std::string& key, const std::string& path) {
  try {
    return MfTyre::fromFile(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    map.fail(key, std::string("cannot load tyre file '") + path + "': " + e.what());
  }
}

/// The `stiffness_law` key of a simplified MF block (default full).
SlipStiffnessLaw readLaw(const ConfigMap& m) {
  return parseLaw(m.choice("stiffness_law", "full", {"full", "linear", "proportional"}));
}

/// One tyre's block of a `motomu fit --simplified` file (every field required).
SimplifiedMf readSimplifiedMf(const ConfigMap& m) {
  SimplifiedMf s;
  s.stiffness_law = readLaw(m);
  s.c = m.requiredNumber("c", 1.0 + 1e-9, 2.0 - 1e-9);  // the peak is reached: 1 < C < 2
  s.e_drive = m.requiredNumber("e_drive", -1e3, 1.0);   // E <= 1: the curve does not bend back
  s.e_brake = m.requiredNumber("e_brake", -1e3, 1.0);
  s.fz0 = m.requiredNumber("fz0", 1.0, 1e6);
  s.kx1 = m.requiredNumber("kx1", 1e-6, 1e4);
  s.kx2 = m.requiredNumber("kx2", -1e4, 1e4);
  s.kx3 = m.requiredNumber("kx3", -1e2, 1e2);
  s.lkx = m.requiredNumber("lkx", 1e-6, 1e3);
  m.finish();
  return s;
}

/// The simplified MFs of a `motomu fit --simplified` file: `same_tyres` and `simplified_mf`
/// (same) or `front` and `rear` (own).
/// Returns the file's same_tyres.
bool readSimplifiedMfFile(const std::string& path, EstimatorModel* model) {
  const ConfigMap f(loadYamlFile(path), path);
  if (!f.has("same_tyres")) f.fail("same_tyres", "expected true or false");
  const bool same = f.boolean("same_tyres", true);
  if (same) {
    model->rear = readSimplifiedMf(f.map("simplified_mf"));
    model->front = model->rear;
  } else {
    model->front = readSimplifiedMf(f.map("front"));
    model->rear = readSimplifiedMf(f.map("rear"));
  }
  f.finish();
  return same;
}
}  // namespace

EstimatorModel EstimatorModel::defaults() {
  return fromConfig(ConfigMap(YAML::Node(), "<defaults>"));
}

EstimatorModel EstimatorModel::fromConfig(const ConfigMap& map, const std::string& default_bike) {
  EstimatorModel model;
  const std::string bike_path = map.path(
      "bike", default_bike.empty() ? dataPath("data/bikes/sport_tourer.yaml") : default_bike);
  model.bike = BikeParameters::fromYamlFile(bike_path);
  model.v_min = map.number("v_min", 1.0, 0.01, 10.0);
  if (map.has("simplified_mf_file")) {
    // Fitted tyres replace the rule from the .tir files (and say whether both are the same).
    for (const char* key : {"front_tyre", "rear_tyre", "simplified_mf"}) {
      if (map.has(key)) {
        map.fail(key, "not allowed with simplified_mf_file (the fitted file sets the tyres)");
      }
    }
    const std::string path = map.path("simplified_mf_file");
    if (!std::filesystem::is_regular_file(path)) {
      map.fail("simplified_mf_file", "cannot read '" + path + "' (a motomu fit --simplified file)");
    }
    const bool same_given = map.has("same_tyres");
    const bool same = map.boolean("same_tyres", true);
    map.finish();
    const bool file_same = readSimplifiedMfFile(path, &model);
    if (same_given && same != file_same) {
      map.fail("same_tyres", "contradicts same_tyres of '" + path + "'");
    }
    return model;
  }
  const std::string front_path =
      map.path("front_tyre", dataPath("data/tyres/front_120_70_ZR17.tir"));
  const std::string rear_path = map.path("rear_tyre", dataPath("data/tyres/rear_180_55_ZR17.tir"));
  const bool same_tyres = map.boolean("same_tyres", true);
  SimplifiedMfOptions options;
  const ConfigMap mf = map.map("simplified_mf");
  options.stiffness_law = readLaw(mf);
  options.sign_dependent_curvature = mf.boolean("sign_dependent_curvature", true);
  options.reference_load = mf.number("reference_load", 0.0, 0.0, 1e5);
  mf.finish();
  map.finish();

  const MfTyre rear = loadTyre(map, "rear_tyre", rear_path);
  model.rear = SimplifiedMf::fromTyre(rear, options);
  if (same_tyres) {
    // The paper presumes equal front and rear characteristics: one mu_max for both tyres.
    model.front = model.rear;
  } else {
    model.front = SimplifiedMf::fromTyre(loadTyre(map, "front_tyre", front_path), options);
  }
  return model;
}

void EstimatorRegistry::add(const std::string& type, Builder builder,
                            std::vector<NumericOption> numeric_options, EstimatorTraits traits) {
  if (builders_.count(type) || composites_.count(type)) {
    throw std::logic_error("estimator type registered twice: " + type);
  }
  builders_[type] = std::move(builder);
  numeric_options_[type] = std::move(numeric_options);
  traits_[type] = traits;
}

const std::vector<NumericOption>& EstimatorRegistry::numericOptions(const std::string& type) const {
  auto it = numeric_options_.find(type);
  if (it == numeric_options_.end()) {
    throw std::invalid_argument("unknown estimator type '" + type + "'");
  }
  return it->second;
}

void EstimatorRegistry::addComposite(const std::string& type, CompositeBuilder builder,
                                     CompositeTraits traits_of) {
  if (builders_.count(type) || composites_.count(type)) {
    throw std::logic_error("estimator type registered twice: " + type);
  }
  composites_[type] = std::move(builder);
  numeric_options_[type] = {};
  if (traits_of) composite_traits_[type] = std::move(traits_of);
}

EstimatorTraits EstimatorRegistry::traits(const ConfigMap& config) const {
  const std::string type = config.string("type");
  if (auto c = composite_traits_.find(type); c != composite_traits_.end()) {
    return c->second(config, *this);
  }
  if (composites_.count(type)) return EstimatorTraits{};
  auto it = traits_.find(type);
  if (it == traits_.end()) config.fail("type", "unknown estimator type '" + type + "'");
  return it->second;
}

std::vector<std::string> EstimatorRegistry::types() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : builders_) out.push_back(k);
  for (const auto& [k, v] : composites_) out.push_back(k);
  return out;
}

std::unique_ptr<Estimator> EstimatorRegistry::build(const ConfigMap& config,
                                                    const BuildContext& context) const {
  std::string known;
  for (const std::string& k : types()) known += (known.empty() ? "" : ", ") + k;
  const std::string type = config.string("type");
  if (auto c = composites_.find(type); c != composites_.end()) {
    return c->second(config, *this, context);
  }
  auto it = builders_.find(type);
  if (it == builders_.end()) {
    config.fail("type", "unknown estimator type '" + type + "' (known: " + known + ")");
  }
  config.string("name", type);
  const EstimatorModel model = EstimatorModel::fromConfig(config.map("model"), context.bike_file);
  const ConfigMap options = config.map("options");
  config.finish();
  auto estimator = it->second(model, options);
  options.finish();
  return estimator;
}

std::unique_ptr<Estimator> EstimatorRegistry::buildFromFile(const std::string& path) const {
  return build(ConfigMap(loadYamlFile(path), path));
}

/// The inner estimator's config node: a name, a .yaml path or an inline mapping.
ConfigMap innerEstimatorConfig(const ConfigMap& config, const std::string& key) {
  if (!config.has(key)) config.fail(key, "required: an estimator name, file or mapping");
  const YAML::Node node = config.node(key);
  const std::string where = config.qualified(key);
  if (node.IsMap() && node["use"]) {
    // {use: NAME, model: {...}, options: {...}}: a shipped config with overrides.
    const ConfigMap use(node, config.file(), where);
    const std::string name = use.string("use");
    const std::string path = dataPath("benchmarks/estimators/" + name + ".yaml");
    if (!std::filesystem::exists(path)) {
      use.fail("use", "no shipped estimator named '" + name + "' (" + path + ")");
    }
    YAML::Node base = YAML::Clone(loadYamlFile(path));
    for (const char* k : {"model", "options"}) {
      if (!use.has(k)) {
        use.allow(k);
        continue;
      }
      const YAML::Node o = use.node(k);
      if (!o.IsMap()) ConfigMap::failAt(o, config.file(), where + "." + k, "expected a mapping");
      if (!base[k] || !base[k].IsMap()) base[k] = YAML::Node(YAML::NodeType::Map);
      for (const auto& kv : o) base[k][kv.first.as<std::string>()] = kv.second;
    }
    use.finish();
    return ConfigMap(base, path);
  }
  if (node.IsMap()) return ConfigMap(node, config.file(), where);
  if (!node.IsScalar()) {
    ConfigMap::failAt(node, config.file(), where, "expected an estimator name, file or mapping");
  }
  const std::string text = node.as<std::string>();
  std::string path;
  if (text.size() > 5 && text.substr(text.size() - 5) == ".yaml") {
    path = resolvePath(text, config.file());
  } else {
    path = dataPath("benchmarks/estimators/" + text + ".yaml");
  }
  if (!std::filesystem::exists(path)) {
    ConfigMap::failAt(node, config.file(), where, "estimator file not found: " + path);
  }
  return ConfigMap(loadYamlFile(path), path);
}

}  // namespace motomu
