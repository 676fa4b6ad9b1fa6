/// @file estimator_factory.cpp
#include "motomu/estimation/estimator_factory.hpp"

#include <filesystem>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/path_checks.hpp"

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

const char* toString(SimplifiedMfSource source) {
  switch (source) {
    case SimplifiedMfSource::kRule:
      return "rule";
    case SimplifiedMfSource::kFile:
      return "file";
    case SimplifiedMfSource::kFit:
      return "fit";
  }
  return "?";
}

EstimatorModel EstimatorModel::defaults() {
  return fromConfig(ConfigMap(YAML::Node(), "<defaults>"));
}

EstimatorModel EstimatorModel::fromConfig(const ConfigMap& map, const std::string& default_bike) {
  return fromConfig(map, default_bike, ModelFiles{}, SimplifiedMfFitter{});
}

namespace {
/// A replacing file (ModelFiles) that is not a readable file: an InputError naming it.
void checkReplacement(const std::string& path, const char* what) {
  if (path.empty() || isRegularFile(path)) return;
  throw InputError(path, 0, "",
                   std::string("cannot read the ") + what + " file" +
                       (pathExists(path) ? " (not a regular file)" : " (no such file)"));
}
}  // namespace

EstimatorModel EstimatorModel::fromConfig(const ConfigMap& map, const std::string& default_bike,
                                          const ModelFiles& replace,
                                          const SimplifiedMfFitter& fitter) {
  checkReplacement(replace.bike, "bike");
  checkReplacement(replace.front_tyre, "front tyre");
  checkReplacement(replace.rear_tyre, "rear tyre");
  EstimatorModel model;
  const std::string config_bike = map.path(
      "bike", default_bike.empty() ? dataPath("data/bikes/sport_tourer.yaml") : default_bike);
  model.bike_file = replace.bike.empty() ? config_bike : replace.bike;
  model.v_min = map.number("v_min", 1.0, 0.01, 10.0);
  // `simplified_mf` is a mapping (options of the rule) or the word `fit`.
  bool fit = false;
  if (map.has("simplified_mf") && !map.node("simplified_mf").IsMap()) {
    const YAML::Node n = map.node("simplified_mf");
    if (!n.IsScalar() || n.Scalar() != "fit") {
      map.fail("simplified_mf",
               "expected a mapping {stiffness_law, sign_dependent_curvature, reference_load} or "
               "'fit' (fitted to the full MF at construction)");
    }
    fit = true;
  }
  const std::string default_front = dataPath("data/tyres/front_120_70_ZR17.tir");
  const std::string default_rear = dataPath("data/tyres/rear_180_55_ZR17.tir");
  SimplifiedMfOptions options;
  if (map.has("simplified_mf_file")) {
    // Fitted tyres replace the rule from the .tir files (and say whether both are the same).
    for (const char* key : {"front_tyre", "rear_tyre", "simplified_mf"}) {
      if (map.has(key)) {
        map.fail(key, "not allowed with simplified_mf_file (the fitted file sets the tyres)");
      }
    }
    const std::string path = map.path("simplified_mf_file");
    if (!isRegularFile(path)) {
      map.fail("simplified_mf_file", "cannot read '" + path + "' (a motomu fit --simplified file)");
    }
    const bool same_given = map.has("same_tyres");
    const bool same = map.boolean("same_tyres", true);
    map.finish();
    const bool file_same = readSimplifiedMfFile(path, &model);
    if (same_given && same != file_same) {
      map.fail("same_tyres", "contradicts same_tyres of '" + path + "'");
    }
    model.same_tyres = file_same;
    if (replace.empty()) {
      model.bike = BikeParameters::fromYamlFile(model.bike_file);
      model.simplified_source = SimplifiedMfSource::kFile;
      model.simplified_mf_file = path;
      return model;
    }
    // The file was fitted for the config's bike and tyres: another bike or tyre is fitted
    // the same way at construction (the file's same_tyres and stiffness law kept).
    fit = true;
    model.fit_replaced_file = true;
    options.stiffness_law = model.rear.stiffness_law;
    model.front_tyre_file = replace.front_tyre.empty() ? default_front : replace.front_tyre;
    model.rear_tyre_file = replace.rear_tyre.empty() ? default_rear : replace.rear_tyre;
  } else {
    const std::string front = map.path("front_tyre", default_front);
    const std::string rear = map.path("rear_tyre", default_rear);
    model.front_tyre_file = replace.front_tyre.empty() ? front : replace.front_tyre;
    model.rear_tyre_file = replace.rear_tyre.empty() ? rear : replace.rear_tyre;
    model.same_tyres = map.boolean("same_tyres", true);
    if (!fit) {
      const ConfigMap mf = map.map("simplified_mf");
      options.stiffness_law = readLaw(mf);
      options.sign_dependent_curvature = mf.boolean("sign_dependent_curvature", true);
      options.reference_load = mf.number("reference_load", 0.0, 0.0, 1e5);
      mf.finish();
    }
    map.finish();
  }
  if (fit && !fitter) {
    map.fail(map.has("simplified_mf") ? "simplified_mf" : "simplified_mf_file",
             "fitting the simplified MF at construction needs the identification's fit: build "
             "through motomu::estimatorRegistry() (motomu CLI, Python) or install one "
             "with EstimatorRegistry::setSimplifiedMfFitter");
  }
  model.bike = BikeParameters::fromYamlFile(model.bike_file);
  const MfTyre rear = loadTyre(map, "rear_tyre", model.rear_tyre_file);
  // With the rule and same_tyres the front file is not read (the rear MF is on both wheels).
  const bool front_needed = fit || !model.same_tyres;
  const MfTyre front = front_needed ? loadTyre(map, "front_tyre", model.front_tyre_file) : rear;
  if (fit) {
    SimplifiedMfFitRequest request;
    request.bike = model.bike;
    request.front = front;
    request.rear = rear;
    request.same_tyres = model.same_tyres;
    request.stiffness_law = options.stiffness_law;
    SimplifiedMfFitOutcome outcome = fitter(request);
    model.front = outcome.front;
    model.rear = outcome.rear;
    model.fit_summary = std::move(outcome.summary);
    model.simplified_source = SimplifiedMfSource::kFit;
    return model;
  }
  model.rear = SimplifiedMf::fromTyre(rear, options);
  if (model.same_tyres) {
    // The paper presumes equal front and rear characteristics: one mu_max for both tyres.
    model.front = model.rear;
  } else {
    model.front = SimplifiedMf::fromTyre(front, options);
  }
  return model;
}

std::string EstimatorModel::describe() const {
  std::string out = "bike " + bike.name + " (" + bike_file + "); ";
  switch (simplified_source) {
    case SimplifiedMfSource::kFile:
      out += "tyres: simplified MF file " + simplified_mf_file;
      break;
    case SimplifiedMfSource::kRule:
      out += same_tyres ? "tyres: rear " + rear_tyre_file + " on both wheels (same_tyres)"
                        : "tyres: front " + front_tyre_file + ", rear " + rear_tyre_file;
      out += "; simplified MF by the .tir rule";
      break;
    case SimplifiedMfSource::kFit:
      out += "tyres: front " + front_tyre_file + ", rear " + rear_tyre_file;
      out += same_tyres ? "; one simplified MF for both wheels" : "; simplified MF per tyre";
      out += fit_replaced_file ? " fitted at construction (instead of the config's "
                                 "simplified_mf_file, fitted for the config's bike and tyres)"
                               : " fitted at construction";
      if (!fit_summary.empty()) out += " (" + fit_summary + ")";
      break;
  }
  return out;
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
  config.string("description", "");  // one line for `motomu estimators`
  const EstimatorModel model =
      EstimatorModel::fromConfig(config.map("model"), context.bike_file, context.replace, fitter_);
  if (context.on_model) context.on_model(model);
  const ConfigMap options = config.map("options");
  config.finish();
  auto estimator = it->second(model, options);
  options.finish();
  return estimator;
}

std::unique_ptr<Estimator> EstimatorRegistry::buildFromFile(const std::string& path,
                                                            const BuildContext& context) const {
  return build(ConfigMap(loadYamlFile(path), path), context);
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
    if (!pathExists(path)) {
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
  if (!pathExists(path)) {
    ConfigMap::failAt(node, config.file(), where, "estimator file not found: " + path);
  }
  return ConfigMap(loadYamlFile(path), path);
}

}  // namespace motomu
