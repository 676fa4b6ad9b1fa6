/// @file suite.cpp
#include "motomu/harness/suite.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <set>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/simulation/scenario.hpp"

namespace motomu::harness {

namespace {
constexpr double kGridTol = 1e-9;

double roundGrid(double v) { return std::round(v * 1e9) / 1e9; }

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::vector<double> readSweep(const ConfigMap& map) {
  if (!map.has("sweep")) {
    map.allow("sweep");
    return Suite::defaultSweep();
  }
  const YAML::Node node = map.yaml()["sweep"];
  std::vector<double> values;
  if (node.IsSequence()) {
    values = map.numberList("sweep");
    if (values.empty()) map.fail("sweep", "expected at least one excitation value");
  } else if (node.IsMap()) {
    const ConfigMap s = map.map("sweep");
    const double from = s.requiredNumber("from", 1e-3, 2.0);
    const double to = s.requiredNumber("to", 1e-3, 2.0);
    const double step = s.requiredNumber("step", 1e-3, 2.0);
    s.finish();
    if (to < from) s.fail("to", "must not be below 'from'");
    values = gridRange(from, to, step);
  } else {
    map.fail("sweep", "expected a list of excitations or a mapping {from, to, step}");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0 && values[i] <= 2.0)) {
      ConfigMap::failAt(node.IsSequence() ? node[i] : node, map.file(),
                        "sweep[" + std::to_string(i) + "]",
                        "excitation must be in (0, 2], got " + std::to_string(values[i]));
    }
    values[i] = roundGrid(values[i]);
  }
  std::sort(values.begin(), values.end());
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (std::abs(values[i] - values[i - 1]) <= kGridTol) {
      map.fail("sweep", "duplicate excitation value " + std::to_string(values[i]));
    }
  }
  return values;
}

/// Reads `scenarios`: file paths or variants {file, name, set: {scenario keys}}; each variant is
/// loaded once so that a bad override or a duplicate variant name fails at its suite entry.
void readScenarios(const ConfigMap& map, Suite* suite) {
  const YAML::Node node = map.node("scenarios");
  std::vector<std::string>& out = suite->scenarios;
  std::vector<YAML::Node>& overrides = suite->scenario_overrides;
  std::set<std::string> names;
  auto add = [&](const YAML::Node& n, const std::string& key) {
    YAML::Node set;  // null: a plain file
    std::string file;
    ScenarioRole role = ScenarioRole::kBoth;
    if (n.IsMap()) {
      const ConfigMap entry(n, map.file(), key);
      file = entry.string("file");
      if (file.empty()) entry.fail("file", "expected a scenario file path");
      const std::string role_name = entry.choice("role", "both", {"train", "test", "both"});
      role = role_name == "train"  ? ScenarioRole::kTrain
             : role_name == "test" ? ScenarioRole::kTest
                                   : ScenarioRole::kBoth;
      // A variant needs a name; {file, role} alone is the plain file with a role.
      const bool variant = entry.has("set") || entry.has("name");
      const std::string name = variant ? entry.string("name") : std::string();
      if (variant && (name.empty() || name.find_first_of("/\\ \t\"") != std::string::npos)) {
        entry.fail("name", "expected a non-empty scenario name without spaces, quotes or slashes");
      }
      if (variant) set = YAML::Node(YAML::NodeType::Map);
      if (entry.has("set")) {
        const YAML::Node o = entry.node("set");
        if (!o.IsMap()) ConfigMap::failAt(o, map.file(), key + ".set", "expected a mapping");
        if (o["name"])
          ConfigMap::failAt(o["name"], map.file(), key + ".set.name",
                            "give the variant's name as " + key + ".name");
        set = YAML::Clone(o);
      } else {
        entry.allow("set");
      }
      if (variant) set["name"] = name;
      entry.finish();
    } else if (n.IsScalar() && !n.Scalar().empty()) {
      file = n.Scalar();
    } else {
      ConfigMap::failAt(n, map.file(), key,
                        "expected a scenario file path or a mapping {file, name, set, role}");
    }
    const std::string path = resolvePath(file, map.file());
    if (!set.IsNull()) {
      // A variant is read here, so that a bad override fails at its suite entry.
      std::string name;
      try {
        name = Scenario::fromYamlFile(path, set).name;
      } catch (const InputError& err) {
        throw InputError(map.file(), lineOf(n), key,
                         "scenario variant (" + path + " with these overrides): " + err.what());
      }
      if (!names.insert(name).second) {
        throw InputError(map.file(), lineOf(n), key,
                         "duplicate scenario variant name '" + name +
                             "' (give each variant a unique name; reports are per name)");
      }
    }
    out.push_back(path);
    overrides.push_back(set);
    suite->scenario_roles.push_back(role);
  };
  if (!node.IsDefined() || node.IsNull()) {
    map.fail("scenarios", "required: a scenario file or a list of them");
  } else if (node.IsScalar()) {
    add(node, "scenarios");
  } else if (node.IsSequence()) {
    if (node.size() == 0) map.fail("scenarios", "expected at least one scenario");
    for (std::size_t i = 0; i < node.size(); ++i) {
      add(node[i], "scenarios[" + std::to_string(i) + "]");
    }
  } else {
    map.fail("scenarios", "expected a scenario file or a list of them");
  }
}

/// The `tuning:` block.
TuningPlan readTuning(const ConfigMap& map, const std::vector<EstimatorSpec>& estimators) {
  const ConfigMap t = map.map("tuning");
  TuningPlan plan;
  plan.evaluations = t.integer("evaluations", plan.evaluations, 1, 100000);
  plan.algorithm =
      t.choice("algorithm", plan.algorithm, {"sbplx", "bobyqa", "neldermead", "direct", "crs2"});
  plan.safety_weight = t.number("safety_weight", 0.0, 0.0, 1e3);
  const ConfigMap params = t.map("params");
  for (auto it = params.yaml().begin(); it != params.yaml().end(); ++it) {
    const std::string name = it->first.Scalar();
    const bool known = std::any_of(estimators.begin(), estimators.end(),
                                   [&](const EstimatorSpec& e) { return e.name == name; });
    if (!known) params.fail(name, "not an estimator of this suite");
    const YAML::Node list = params.node(name);
    if (!list.IsSequence() || list.size() == 0) {
      ConfigMap::failAt(list, map.file(), params.qualified(name),
                        "expected a non-empty list of option keys (KEY or KEY=LO:HI)");
    }
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar() || list[i].Scalar().empty()) {
        ConfigMap::failAt(list[i], map.file(),
                          params.qualified(name) + "[" + std::to_string(i) + "]",
                          "expected an option key (KEY or KEY=LO:HI)");
      }
      keys.push_back(list[i].Scalar());
    }
    plan.params.emplace_back(name, keys);
  }
  params.finish();
  t.finish();
  return plan;
}

/// Merges `src` into `target`: mappings key by key (recursively), a null value removes the key
/// (as in a JSON merge patch), anything else replaces.
void deepMerge(YAML::Node target, const YAML::Node& src) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (it->second.IsNull()) {
      target.remove(k);
      continue;
    }
    YAML::Node t = target[k];
    if (it->second.IsMap() && t.IsDefined() && t.IsMap()) {
      deepMerge(t, it->second);
    } else {
      target[k] = YAML::Clone(it->second);
    }
  }
}

/// The shipped config file of estimator `name` (a suite entry `- NAME` or `use: NAME`, at
/// `node`): a path or an unknown name is an InputError naming the suite's file, line and key.
std::string shippedConfigFor(const YAML::Node& node, const std::string& name, const ConfigMap& map,
                             const std::string& key) {
  if (name.find('/') != std::string::npos ||
      (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0)) {
    throw InputError(map.file(), lineOf(node), key,
                     "expected the name of a shipped estimator config (benchmarks/estimators/"
                     "NAME.yaml, e.g. ekf), got the path '" +
                         name +
                         "'; a config of your own goes inline: {type: ..., name: ..., "
                         "model: ..., options: ...}");
  }
  try {
    return estimatorConfigPath(name);
  } catch (const InputError& e) {
    const std::string what = std::string(e.what()).substr(e.file().size() + 2);
    throw InputError(map.file(), lineOf(node), key, what);
  }
}

std::vector<EstimatorSpec> readEstimators(const ConfigMap& map) {
  const YAML::Node node = map.node("estimators");
  if (!node.IsDefined() || node.IsNull()) {
    map.fail("estimators", "required: a list of estimator names or inline configs");
  }
  if (!node.IsSequence() || node.size() == 0) {
    map.fail("estimators", "expected a non-empty list of estimator names or inline configs");
  }
  std::vector<EstimatorSpec> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = "estimators[" + std::to_string(i) + "]";
    const YAML::Node e = node[i];
    EstimatorSpec spec;
    if (e.IsScalar()) {
      spec.file = shippedConfigFor(e, e.Scalar(), map, key);
      spec.config = loadYamlFile(spec.file);
      const ConfigMap cfg(spec.config, spec.file);
      for (const char* k :
           {"model", "options", "inner", "fusion", "alignment", "fast", "slow", "adopt"})
        cfg.allow(k);
      spec.type = cfg.string("type");
      spec.name = cfg.string("name", e.Scalar());
      cfg.string("description", "");
      cfg.finish();
    } else if (e.IsMap() && e["use"]) {
      // A shipped config with overrides: {use: NAME, name: ..., model: {...}, options: {...}}
      // (a wrapper: also fusion: {...} or alignment: {...} merged, inner: replaced).
      const ConfigMap cfg(e, map.file(), key);
      const std::string use = cfg.string("use");
      spec.file = shippedConfigFor(e["use"], use, map, key + ".use");
      YAML::Node base = YAML::Clone(loadYamlFile(spec.file));
      if (!base.IsMap()) ConfigMap::failAt(base, spec.file, "", "expected a mapping");
      const ConfigMap base_cfg(base, spec.file);
      spec.type = base_cfg.string("type");
      spec.name = cfg.string("name", use);
      // A wrapper's inner (a two-timescale estimator's fast) estimator is replaced as a whole.
      for (const char* k : {"inner", "fast"}) {
        if (cfg.has(k)) {
          base[k] = cfg.node(k);
        } else {
          cfg.allow(k);
        }
      }
      // model and options go to the estimator that has them: a wrapper's inline inner one.
      YAML::Node estimator = innermostEstimatorConfig(base);
      for (const char* k : {"model", "options", "fusion", "alignment", "slow", "adopt"}) {
        if (!cfg.has(k)) {
          cfg.allow(k);
          continue;
        }
        const YAML::Node o = cfg.node(k);
        if (!o.IsMap()) ConfigMap::failAt(o, map.file(), key + "." + k, "expected a mapping");
        const bool inner_key = std::string(k) == "model" || std::string(k) == "options";
        YAML::Node target;
        target.reset(inner_key ? estimator : base);
        if (!target[k] || !target[k].IsMap()) target[k] = YAML::Node(YAML::NodeType::Map);
        deepMerge(target[k], o);
      }
      cfg.finish();
      base["name"] = spec.name;
      spec.config = base;
      spec.overrides_file = map.file();
      spec.overrides_line = lineOf(e);
      spec.overrides_key = key;
    } else if (e.IsMap()) {
      spec.file = map.file();
      spec.prefix = key;
      spec.config = e;
      const ConfigMap cfg(e, map.file(), key);
      for (const char* k :
           {"model", "options", "inner", "fusion", "alignment", "fast", "slow", "adopt"})
        cfg.allow(k);
      spec.type = cfg.string("type");
      spec.name = cfg.string("name", spec.type);
      cfg.string("description", "");
      cfg.finish();
    } else {
      ConfigMap::failAt(e, map.file(), key,
                        "expected an estimator name or a mapping with type/name/model/options");
    }
    if (spec.name.empty()) ConfigMap::failAt(e, map.file(), key, "empty estimator name");
    if (spec.name.find_first_of("/\\ \t\"") != std::string::npos) {
      ConfigMap::failAt(e, map.file(), key + ".name",
                        "estimator name '" + spec.name +
                            "' must not contain spaces, quotes or slashes (it names files)");
    }
    if (!names.insert(spec.name).second) {
      throw InputError(
          map.file(), lineOf(e), key,
          "duplicate estimator name '" + spec.name + "' (give each entry a unique 'name:')");
    }
    out.push_back(std::move(spec));
  }
  return out;
}
}  // namespace

YAML::Node innermostEstimatorConfig(const YAML::Node& config) {
  YAML::Node n;
  n.reset(config);
  while (n.IsMap() && n["inner"] && n["inner"].IsMap() && n["inner"]["type"]) {
    YAML::Node inner = n["inner"];
    n.reset(inner);
  }
  return n;
}

double randomStartDelay(long long seed, double segment, double step) {
  if (!(segment > 0.0 && step > 0.0) || !std::isfinite(segment) || !std::isfinite(step)) {
    throw std::invalid_argument("randomStartDelay: segment and step must be > 0");
  }
  // splitmix64 (Steele, Lea and Flood 2014) of the seed, off the sensor noise's stream.
  std::uint64_t z = static_cast<std::uint64_t>(seed) ^ 0x5374617274506861ULL;
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const auto n = static_cast<std::uint64_t>(std::max(1.0, std::round(2.0 * segment / step)));
  return static_cast<double>(z % n) * step;
}

std::vector<double> gridRange(double from, double to, double step) {
  std::vector<double> out;
  const int n = static_cast<int>(std::floor((to - from) / step + kGridTol));
  for (int k = 0; k <= n; ++k) out.push_back(roundGrid(from + k * step));
  return out;
}

std::vector<double> Suite::defaultSweep() { return gridRange(0.30, 0.95, 0.05); }

Suite Suite::fromFile(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const ConfigMap map(root, path);
  Suite s;
  s.file = path;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (it->first.IsScalar()) s.lines[it->first.Scalar()] = harness::lineOf(it->first);
  }
  s.name = map.string("name");
  // The name is the default output directory results/NAME: no path separators, no "..".
  const bool name_ok =
      !s.name.empty() && s.name[0] != '.' && std::all_of(s.name.begin(), s.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!name_ok) {
    map.fail("name",
             "expected a suite name of letters, digits, '_', '-' and '.' (not starting "
             "with '.'; it names the directory results/NAME), got '" +
                 s.name + "'");
  }
  map.string("description", "");
  readScenarios(map, &s);
  s.estimators = readEstimators(map);
  s.holdout_seeds = map.integer("holdout_seeds", 0, 0, 100000);
  if (map.has("tuning")) {
    s.tuning = readTuning(map, s.estimators);
  } else {
    map.allow("tuning");
  }
  s.reference_excitation = roundGrid(map.number("reference_excitation", 0.8, 1e-3, 2.0));
  s.sweep = readSweep(map);
  s.seeds = map.integer("seeds", 20, 1, 100000);
  if (map.has("base_seed")) {
    s.base_seed = static_cast<long long>(map.integer("base_seed", 0, 0, 2000000000));
  } else {
    map.allow("base_seed");
  }
  if (map.has("duration_s")) {
    s.duration_s = map.number("duration_s", 0.0, 0.1, 1e5);
  } else {
    map.allow("duration_s");
  }
  s.metrics.band = map.number("band", 0.10, 1e-4, 0.99);
  s.metrics.rmse_skip_s = map.number("rmse_skip_s", 1.0, 0.0, 1e4);
  s.required_fraction = map.number("required_fraction", 0.95, 0.01, 1.0);
  s.trace_rate_hz = map.number("trace_rate_hz", 100.0, 0.1, 1e5);
  s.estimator_bike =
      map.choice("estimator_bike", "scenario", {"scenario", "estimator"}) == "scenario"
          ? EstimatorBike::kScenario
          : EstimatorBike::kEstimator;
  s.random_start_phase = map.boolean("random_start_phase", false);
  map.finish();
  return s;
}

const char* toString(EstimatorBike bike) {
  return bike == EstimatorBike::kScenario ? "scenario" : "estimator";
}

const char* toString(ScenarioRole role) {
  switch (role) {
    case ScenarioRole::kTrain:
      return "train";
    case ScenarioRole::kTest:
      return "test";
    case ScenarioRole::kBoth:
      break;
  }
  return "both";
}

Suite Suite::part(SuitePart which) const {
  if (which == SuitePart::kAll) return *this;
  Suite out = *this;
  out.scenarios.clear();
  out.scenario_roles.clear();
  out.scenario_overrides.clear();
  const ScenarioRole excluded =
      which == SuitePart::kTrain ? ScenarioRole::kTest : ScenarioRole::kTrain;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const ScenarioRole role = i < scenario_roles.size() ? scenario_roles[i] : ScenarioRole::kBoth;
    if (role == excluded) continue;
    // A role-both scenario is test data only through its held-out seeds.
    if (which == SuitePart::kTest && role == ScenarioRole::kBoth && holdout_seeds == 0) continue;
    out.scenarios.push_back(scenarios[i]);
    out.scenario_roles.push_back(role);
    out.scenario_overrides.push_back(i < scenario_overrides.size() ? scenario_overrides[i]
                                                                   : YAML::Node());
  }
  const char* part_name = which == SuitePart::kTrain ? "training" : "test";
  if (out.scenarios.empty()) {
    throw InputError(file, 0, "scenarios",
                     std::string("the suite has no ") + part_name +
                         " data: give scenarios a role (train / test) or holdout_seeds");
  }
  if (which == SuitePart::kTest) {
    const bool only_test_scenarios =
        std::all_of(out.scenario_roles.begin(), out.scenario_roles.end(),
                    [](ScenarioRole r) { return r == ScenarioRole::kTest; });
    // Held-out seeds when there are any; test-only scenarios keep the training seeds otherwise.
    if (holdout_seeds > 0) {
      out.seed_offset = seed_offset + seeds;
      out.seeds = holdout_seeds;
    } else if (!only_test_scenarios) {
      throw InputError(file, 0, "holdout_seeds", "no held-out seeds for role-both scenarios");
    }
  }
  out.name = name + (which == SuitePart::kTrain ? "-train" : "-test");
  return out;
}

int Suite::lineOf(const std::string& key) const {
  const auto it = lines.find(key);
  return it == lines.end() ? 0 : it->second;
}

void Suite::applyQuick() {
  seeds = 2;
  sweep = {0.4, 0.6, 0.8};
}

void Suite::setSeeds(int n) {
  if (n < 1) throw InputError("", 0, "seeds", "--seeds must be >= 1");
  seeds = n;
}

std::vector<double> Suite::excitations() const {
  std::vector<double> out = sweep;
  if (referenceIndex() == static_cast<int>(sweep.size())) out.push_back(reference_excitation);
  return out;
}

int Suite::referenceIndex() const {
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    if (std::abs(sweep[i] - reference_excitation) <= kGridTol) return static_cast<int>(i);
  }
  return static_cast<int>(sweep.size());
}

bool Suite::onGrid(int excitation_index) const {
  return excitation_index >= 0 && excitation_index < static_cast<int>(sweep.size());
}

void Suite::validateEstimators() const {
  for (const auto& e : estimators) {
    try {
      estimatorRegistry().build(ConfigMap(e.config, e.file, e.prefix));
    } catch (const InputError& err) {
      if (e.overrides_file.empty()) throw;
      // The merged config mixes the shipped file and the suite's overrides: name both.
      throw InputError(
          e.overrides_file, e.overrides_line, e.overrides_key,
          "estimator '" + e.name + "' (shipped config with these overrides): " + err.what());
    }
  }
}

}  // namespace motomu::harness
