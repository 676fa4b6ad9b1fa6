/// @file tuning.cpp
/// `motomu tune`: the objective (tuning.hpp), parameter resolution against the estimator's
/// option table, and the NLopt search. NLopt stays in this file.
#include "motomu/harness/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/identification/nlopt_adapter.hpp"

namespace motomu::harness {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Length of the window of step `index` (1-based) of a scenario.
double windowLength(const ScenarioInfo& si, int index) {
  const double start = si.step_times[index - 1];
  const double end =
      index < static_cast<int>(si.step_times.size()) ? si.step_times[index] : si.duration_s;
  return std::max(end - start, 1e-9);
}

/// The node at a dotted key ("ipopt.tol") below `root`: with `create`, missing or non-mapping
/// levels on the way become mappings and the returned node can be assigned; without, an
/// undefined or null node when a level is missing.
YAML::Node nodeAt(const YAML::Node& root, const std::string& dotted, bool create) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', begin);
    parts.push_back(dotted.substr(begin, dot == std::string::npos ? dot : dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  YAML::Node n;
  n.reset(root);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!create) {
      const YAML::Node& view = n;
      if (!view.IsMap() || !view[parts[i]]) return YAML::Node();
      YAML::Node child = view[parts[i]];
      n.reset(child);
      continue;
    }
    YAML::Node child = n[parts[i]];
    if (i + 1 < parts.size() && !child.IsMap()) child = YAML::Node(YAML::NodeType::Map);
    n.reset(child);
  }
  return n;
}

double parseNumber(const std::string& text, const std::string& where, const std::string& key) {
  if (text.find_first_of("xX") != std::string::npos) {
    throw InputError(where, 0, key, "expected a decimal number, got '" + text + "'");
  }
  try {
    std::size_t pos = 0;
    const double v = std::stod(text, &pos);
    if (pos != text.size() || !std::isfinite(v)) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw InputError(where, 0, key, "expected a finite number, got '" + text + "'");
  }
}

/// Evaluates one estimator's options on one part of a suite: the truths are simulated once,
/// every evaluation replays all cases in forked workers.
class PartEvaluator {
 public:
  PartEvaluator(const Suite& part, int jobs, double safety_weight)
      : runner_(part), jobs_(jobs), safety_weight_(safety_weight) {
    runner_.precomputeTruths();
    cases_ = enumerateCases(runner_.info());
    // Only the grid excitations enter the objective: skip the appended reference.
    std::vector<CaseSpec> grid;
    for (const auto& c : cases_) {
      if (c.excitation_index < runner_.info().sweep_size) grid.push_back(c);
    }
    for (auto& c : grid) c.trace = false;
    grid_ = grid;
    tasks_ = makeTasks(runner_.info(), grid_);
  }

  ObjectiveValue evaluate(const YAML::Node& config) {
    runner_.setEstimatorConfig(0, config);
    const std::vector<CaseResult> results = runTasks(
        cases_, tasks_, [&](const std::vector<CaseSpec>& c) { return runner_.runTask(c); }, jobs_);
    return tuningObjective(runner_.info(), results, 0, safety_weight_);
  }

  int cases() const { return static_cast<int>(grid_.size()); }

 private:
  SuiteRunner runner_;
  int jobs_;
  double safety_weight_;
  std::vector<CaseSpec> cases_, grid_;
  std::vector<Task> tasks_;
};

/// NLopt's algorithm of each TuningAlgorithm, in the enum's order.
constexpr identification::NloptAlgorithm kSearchAlgorithms[] = {
    identification::NloptAlgorithm::kLnSbplx, identification::NloptAlgorithm::kLnBobyqa,
    identification::NloptAlgorithm::kLnNelderMead, identification::NloptAlgorithm::kGnDirectL,
    identification::NloptAlgorithm::kGnCrs2Lm};
static_assert(sizeof(kSearchAlgorithms) / sizeof(kSearchAlgorithms[0]) ==
                  static_cast<std::size_t>(TuningAlgorithm::kCrs2) + 1,
              "one NLopt algorithm per TuningAlgorithm");

identification::NloptAlgorithm nloptAlgorithm(TuningAlgorithm a) {
  return kSearchAlgorithms[static_cast<std::size_t>(a)];
}

/// The report's status: NLopt's result name in lower case ("xtol_reached", "forced_stop"), or
/// "nlopt: " and NLopt's message when it failed.
std::string tuningStatus(const identification::NloptOutcome& o) {
  if (!o.message.empty() && o.result != "FORCED_STOP") return "nlopt: " + o.message;
  std::string s = o.result;
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Parameter values from the search vector (log-space entries exponentiated, integers rounded).
std::vector<double> fromSearch(const std::vector<TunedParameter>& params,
                               const std::vector<double>& x) {
  std::vector<double> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    v[i] = params[i].log_scale ? std::exp(x[i]) : x[i];
    v[i] = std::clamp(v[i], params[i].lower, params[i].upper);
    if (params[i].integer) v[i] = std::round(v[i]);
  }
  return v;
}

double toSearch(const TunedParameter& p, double v) { return p.log_scale ? std::log(v) : v; }

nlohmann::json objectiveJson(const ObjectiveValue& o) {
  return {{"value", o.value},
          {"delay_term", o.delay_term},
          {"safety_term", o.safety_term},
          {"steps", o.steps},
          {"converged", o.converged},
          {"downward_steps", o.downward_steps},
          {"failed_cases", o.failed_cases}};
}

}  // namespace

ObjectiveValue tuningObjective(const RunInfo& info, const std::vector<CaseResult>& results,
                               int estimator, double safety_weight) {
  const std::vector<CaseSpec> cases = enumerateCases(info);
  ObjectiveValue o;
  double delay_sum = 0.0, safety_sum = 0.0;
  for (const CaseResult& r : results) {
    if (r.id < 0 || r.id >= static_cast<int>(cases.size())) {
      throw std::invalid_argument("tuningObjective: case id " + std::to_string(r.id) +
                                  " is not a case of the run");
    }
    const CaseSpec& c = cases[r.id];
    if (c.estimator != estimator || c.excitation_index >= info.sweep_size) continue;
    const ScenarioInfo& si = info.scenarios[c.scenario];
    if (!r.ok) {
      ++o.failed_cases;
      o.steps += si.scoredSteps();
      delay_sum += static_cast<double>(si.scoredSteps());
      continue;
    }
    for (const WindowMetrics& w : r.metrics.windows) {
      if (w.index < 1) continue;
      const double length = windowLength(si, w.index);
      ++o.steps;
      if (w.converged) {
        ++o.converged;
        delay_sum += std::min(1.0, *w.delay_s / length);
      } else {
        delay_sum += 1.0;
      }
      if (w.downward()) {
        ++o.downward_steps;
        safety_sum += std::min(1.0, w.overestimate_s / length);
      }
    }
  }
  o.delay_term = o.steps > 0 ? delay_sum / o.steps : 1.0;
  o.safety_term = o.downward_steps > 0 ? safety_sum / o.downward_steps : 0.0;
  o.value = o.delay_term + safety_weight * o.safety_term;
  return o;
}

std::vector<TunedParameter> resolveParameters(const std::string& wrapper_type,
                                              const YAML::Node& whole_config,
                                              const std::vector<std::string>& specs,
                                              const std::string& where) {
  // A wrapper's (fused, aligned) parameters are its inline inner estimator's options.
  const YAML::Node config = innermostEstimatorConfig(whole_config);
  const std::string type = config.IsMap() && config["type"] && config["type"].IsScalar()
                               ? config["type"].as<std::string>()
                               : wrapper_type;
  const std::vector<NumericOption>& table = estimatorRegistry().numericOptions(type);
  std::vector<TunedParameter> out;
  std::set<std::string> seen;
  for (const std::string& spec : specs) {
    const std::size_t eq = spec.find('=');
    const std::string key = spec.substr(0, eq);
    const auto it = std::find_if(table.begin(), table.end(),
                                 [&](const NumericOption& n) { return n.key == key; });
    if (it == table.end()) {
      std::string known;
      for (const auto& n : table) known += (known.empty() ? "" : ", ") + n.key;
      throw InputError(
          where, 0, key,
          "not a numeric option of estimator type '" + type + "' (known: " + known + ")");
    }
    if (!seen.insert(key).second) throw InputError(where, 0, key, "parameter given twice");
    TunedParameter p;
    p.key = key;
    p.integer = it->kind == OptionKind::kInteger;
    const YAML::Node value = nodeAt(config["options"], key, false);
    if (!value || !value.IsScalar()) {
      throw InputError(where, 0, key,
                       "the estimator config has no value for options." + key +
                           " to start from (write it into the config)");
    }
    p.initial = parseNumber(value.Scalar(), where, key);
    if (!(p.initial >= it->min && p.initial <= it->max)) {
      throw InputError(where, 0, key, "the start value is outside the valid range");
    }
    p.log_scale = it->scale == OptionScale::kLog && it->min > 0.0;
    if (eq != std::string::npos) {
      const std::string range = spec.substr(eq + 1);
      const std::size_t colon = range.find(':');
      if (colon == std::string::npos) {
        throw InputError(where, 0, key, "expected KEY=LO:HI, got '" + spec + "'");
      }
      p.lower = parseNumber(range.substr(0, colon), where, key);
      p.upper = parseNumber(range.substr(colon + 1), where, key);
      if (!(p.lower < p.upper)) {
        throw InputError(where, 0, key, "empty search range (need LO < HI)");
      }
      if (p.lower < it->min || p.upper > it->max) {
        throw InputError(where, 0, key,
                         fmt::format("search range [{}, {}] leaves the valid range [{}, {}]",
                                     p.lower, p.upper, it->min, it->max));
      }
    } else if (p.log_scale) {
      if (!(p.initial > 0.0)) {
        throw InputError(where, 0, key, "a log-scale option needs a positive start value");
      }
      p.lower = std::max(it->min, p.initial / 10.0);
      p.upper = std::min(it->max, p.initial * 10.0);
    } else if (p.initial != 0.0) {
      p.lower = std::max(it->min, p.initial - 0.5 * std::abs(p.initial));
      p.upper = std::min(it->max, p.initial + 0.5 * std::abs(p.initial));
    } else if (std::isfinite(it->min) && std::isfinite(it->max) && it->max - it->min < 1e12) {
      p.lower = it->min;
      p.upper = it->max;
    } else {
      throw InputError(where, 0, key, "start value 0 and no finite range: give KEY=LO:HI");
    }
    if (p.log_scale && !(p.lower > 0.0)) {
      throw InputError(where, 0, key, "a log-scale search needs LO > 0");
    }
    if (!(p.lower < p.upper)) {
      throw InputError(where, 0, key, "the valid range leaves nothing to search");
    }
    p.initial = std::clamp(p.initial, p.lower, p.upper);
    out.push_back(p);
  }
  if (out.empty()) throw InputError(where, 0, "params", "no parameters to tune");
  return out;
}

YAML::Node withParameters(const YAML::Node& config, const std::vector<TunedParameter>& params,
                          const std::vector<double>& values) {
  YAML::Node out = YAML::Clone(config);
  YAML::Node target = innermostEstimatorConfig(out);
  if (!target["options"] || !target["options"].IsMap()) {
    target["options"] = YAML::Node(YAML::NodeType::Map);
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    YAML::Node n = nodeAt(target["options"], params[i].key, true);
    if (params[i].integer) {
      n = static_cast<long long>(std::llround(values[i]));
    } else {
      n = fmt::format("{}", values[i]);  // shortest round-trip form
    }
  }
  return out;
}

TuningAlgorithm tuningAlgorithmFromString(const std::string& name) {
  if (name == "sbplx") return TuningAlgorithm::kSubplex;
  if (name == "bobyqa") return TuningAlgorithm::kBobyqa;
  if (name == "neldermead") return TuningAlgorithm::kNelderMead;
  if (name == "direct") return TuningAlgorithm::kDirect;
  if (name == "crs2") return TuningAlgorithm::kCrs2;
  throw InputError("", 0, "--algorithm",
                   "expected sbplx, bobyqa, neldermead, direct or crs2, got '" + name + "'");
}

const char* toString(TuningAlgorithm a) {
  switch (a) {
    case TuningAlgorithm::kBobyqa:
      return "bobyqa";
    case TuningAlgorithm::kNelderMead:
      return "neldermead";
    case TuningAlgorithm::kDirect:
      return "direct";
    case TuningAlgorithm::kCrs2:
      return "crs2";
    case TuningAlgorithm::kSubplex:
      break;
  }
  return "sbplx";
}

TuningResult tuneEstimator(const Suite& suite, const TuningOptions& options) {
  const auto t0 = Clock::now();
  const auto it = std::find_if(suite.estimators.begin(), suite.estimators.end(),
                               [&](const EstimatorSpec& e) { return e.name == options.estimator; });
  if (it == suite.estimators.end()) {
    std::string names;
    for (const auto& e : suite.estimators) names += (names.empty() ? "" : ", ") + e.name;
    throw InputError(suite.file, 0, "--estimator",
                     "no estimator '" + options.estimator + "' in the suite (" + names + ")");
  }
  if (options.evaluations < 1) throw InputError("", 0, "--evaluations", "expected >= 1");
  TuningResult r;
  r.estimator = it->name;
  r.type = it->type;
  r.algorithm = toString(options.algorithm);
  r.budget = options.evaluations;
  r.params = resolveParameters(it->type, it->config, options.params,
                               suite.file.empty() ? "--params" : suite.file);
  Suite train = suite.part(SuitePart::kTrain);
  Suite test = suite.part(SuitePart::kTest);
  train.estimators = {*it};
  test.estimators = {*it};
  train.validateEstimators();

  PartEvaluator train_eval(train, options.jobs, options.safety_weight);
  PartEvaluator test_eval(test, options.jobs, options.safety_weight);
  r.train_cases = train_eval.cases();
  r.test_cases = test_eval.cases();

  std::vector<double> initial;
  for (const auto& p : r.params) initial.push_back(p.initial);
  r.train_default = train_eval.evaluate(withParameters(it->config, r.params, initial));

  const std::size_t n = r.params.size();
  identification::NloptOptions search;
  search.algorithm = nloptAlgorithm(options.algorithm);
  search.lower.resize(n);
  search.upper.resize(n);
  std::vector<double> x(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    search.lower[i] = toSearch(r.params[i], r.params[i].lower);
    search.upper[i] = toSearch(r.params[i], r.params[i].upper);
    x[i] = toSearch(r.params[i], r.params[i].initial);
    step[i] = 0.25 * (search.upper[i] - search.lower[i]);
  }
  search.max_evaluations = options.evaluations;
  search.x_tolerance_abs = 1e-3;
  if (options.algorithm != TuningAlgorithm::kDirect &&
      options.algorithm != TuningAlgorithm::kCrs2) {
    search.initial_step = step;
  }
  search.seed = options.seed;

  // The start point is the first evaluation of every local method: reuse its value.
  double best = r.train_default.value;
  std::vector<double> best_values = initial;
  const auto objective = [&](const std::vector<double>& xs, std::vector<double>&) -> double {
    const auto e0 = Clock::now();
    const std::vector<double> values = fromSearch(r.params, xs);
    TuningEvaluation ev;
    ev.index = static_cast<int>(r.history.size()) + 1;
    ev.values = values;
    ev.objective = train_eval.evaluate(withParameters(it->config, r.params, values));
    if (ev.objective.value < best) {
      best = ev.objective.value;
      best_values = values;
    }
    ev.best = best;
    ev.wall_s = secondsSince(e0);
    r.history.push_back(ev);
    if (options.progress) options.progress(ev);
    return ev.objective.value;
  };
  try {
    r.status = tuningStatus(identification::nloptMinimise(search, objective, x));
  } catch (const std::exception& e) {  // an evaluation failed
    throw std::runtime_error(std::string("tuning stopped: ") + e.what());
  }
  r.tuned = best_values;
  r.tuned_config = withParameters(it->config, r.params, r.tuned);
  // Re-score the best values on both parts (the training score is identical by determinism).
  r.train_tuned = train_eval.evaluate(r.tuned_config);
  r.test_default = test_eval.evaluate(withParameters(it->config, r.params, initial));
  r.test_tuned = test_eval.evaluate(r.tuned_config);
  r.wall_s = secondsSince(t0);
  return r;
}

nlohmann::json tuningReportJson(const TuningResult& r) {
  nlohmann::json j;
  j["estimator"] = r.estimator;
  j["type"] = r.type;
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t i = 0; i < r.params.size(); ++i) params[r.params[i].key] = r.tuned[i];
  j["params"] = params;
  j["evaluations"] = static_cast<int>(r.history.size());
  j["algorithm"] = r.algorithm;
  j["status"] = r.status;
  j["objective"] = {{"train", {{"default", r.train_default.value}, {"tuned", r.train_tuned.value}}},
                    {"test", {{"default", r.test_default.value}, {"tuned", r.test_tuned.value}}}};
  nlohmann::json search = nlohmann::json::array();
  for (const auto& p : r.params) {
    search.push_back({{"key", p.key},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"scale", p.log_scale ? "log" : "linear"},
                      {"default", p.initial}});
  }
  nlohmann::json history = nlohmann::json::array();
  for (const auto& ev : r.history) {
    history.push_back({{"index", ev.index},
                       {"values", ev.values},
                       {"objective", ev.objective.value},
                       {"best", ev.best},
                       {"wall_s", ev.wall_s}});
  }
  j["details"] = {{"search_space", search},
                  {"train",
                   {{"cases", r.train_cases},
                    {"default", objectiveJson(r.train_default)},
                    {"tuned", objectiveJson(r.train_tuned)}}},
                  {"test",
                   {{"cases", r.test_cases},
                    {"default", objectiveJson(r.test_default)},
                    {"tuned", objectiveJson(r.test_tuned)}}},
                  {"wall_s", r.wall_s},
                  {"history", history}};
  return j;
}

std::string tunedConfigYaml(const TuningResult& r, const std::string& command) {
  std::ostringstream out;
  out << "# Tuned by motomu tune (docs/tuning.md); a complete estimator config.\n";
  out << "# command: " << command << "\n";
  out << fmt::format("# search: {} of {} evaluations ({}), status {}, {:.0f} s\n", r.history.size(),
                     r.budget, r.algorithm, r.status, r.wall_s);
  out << "# parameters:";
  for (std::size_t i = 0; i < r.params.size(); ++i) {
    out << fmt::format(" {} {:.4g} -> {:.4g};", r.params[i].key, r.params[i].initial, r.tuned[i]);
  }
  out << "\n";
  out << fmt::format(
      "# objective (mean delay / window, not converged = 1): train {:.4f} -> {:.4f} ({} cases), "
      "held-out test {:.4f} -> {:.4f} ({} cases)\n",
      r.train_default.value, r.train_tuned.value, r.train_cases, r.test_default.value,
      r.test_tuned.value, r.test_cases);
  // Named NAME-tuned, so that a suite can list it beside the shipped NAME.
  YAML::Node config = YAML::Clone(r.tuned_config);
  if (config["name"] && config["name"].IsScalar()) {
    const std::string name = config["name"].as<std::string>();
    if (name.size() < 6 || name.compare(name.size() - 6, 6, "-tuned") != 0) {
      config["name"] = name + "-tuned";
    }
  }
  YAML::Emitter em;
  em << config;
  out << em.c_str() << "\n";
  return out.str();
}

}  // namespace motomu::harness
