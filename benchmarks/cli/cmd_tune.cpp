/// @file cmd_tune.cpp
/// `motomu tune SUITE.yaml --estimator NAME [--params K,...] [--evaluations N] [--algorithm A]
/// [--jobs N] --out TUNED.yaml [--report TUNE.json]`: tunes an estimator's options on the
/// suite's training part and scores default and tuned values on its held-out part.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "common_options.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/core/path_checks.hpp"
#include "motomu/harness/suite.hpp"
#include "motomu/harness/tuning.hpp"

namespace motomu::cli {
namespace {

namespace fs = std::filesystem;

struct TuneArgs {
  std::string suite, estimator, out, report, algorithm;
  std::vector<std::string> params;
  int evaluations = 0;
  int jobs = 0;
  double safety_weight = 0.0;
  CLI::Option* safety_weight_option = nullptr;
  unsigned seed = 1;
};

/// Rewrites the `model:` paths of a config (resolved against `from_file`) relative to the
/// directory of `to_file`, so that the written config finds the same bike and tyre files.
void relocateModelPaths(YAML::Node config, const std::string& from_file,
                        const std::string& to_file) {
  YAML::Node model = config["model"];
  if (!model || !model.IsMap()) return;
  const fs::path to_dir = fs::absolute(to_file).parent_path();
  for (auto it = model.begin(); it != model.end(); ++it) {
    if (!it->second.IsScalar()) continue;
    const std::string value = it->second.Scalar();
    const std::string resolved = resolvePath(value, from_file);
    if (value.empty() || !isRegularFile(resolved)) continue;
    it->second = fs::relative(fs::absolute(resolved), to_dir).string();
  }
}

int run(const TuneArgs& a) {
  const std::vector<NamedPath> outputs = {{a.out, "--out"}, {a.report, "--report"}};
  checkOutputPaths({{a.suite, "SUITE"}}, outputs);
  harness::Suite suite = harness::Suite::fromFile(a.suite);
  // The files the suite names (estimator configs, scenarios) are inputs too.
  std::vector<NamedPath> suite_files;
  for (const auto& e : suite.estimators) {
    suite_files.push_back({e.file, "SUITE's estimator '" + e.name + "'"});
  }
  for (const std::string& scenario : suite.scenarios) {
    suite_files.push_back({scenario, "SUITE's scenario"});
  }
  checkOutputPaths(suite_files, outputs);
  // The command line's values are checked as the command line's (not as the suite's).
  {
    std::string names;
    bool found = false;
    for (const auto& e : suite.estimators) {
      names += (names.empty() ? "" : ", ") + e.name;
      found = found || e.name == a.estimator;
    }
    if (!found)
      throw InputError("command line", 0, "--estimator",
                       "no estimator named '" + a.estimator + "' in the suite " + a.suite +
                           " (its estimators: " + names + ")");
  }
  if (a.safety_weight_option->count() > 0 && !(a.safety_weight >= 0 && a.safety_weight <= 1000))
    throw InputError("command line", 0, "--safety-weight",
                     fmt::format("expected a weight in [0, 1000], got {}", a.safety_weight));
  harness::TuningOptions opt;
  opt.estimator = a.estimator;
  opt.jobs = a.jobs > 0 ? a.jobs : defaultJobs();
  opt.seed = a.seed;
  // The suite's tuning block is the shared budget; the command line overrides it.
  if (suite.tuning) {
    opt.evaluations = suite.tuning->evaluations;
    opt.algorithm = harness::tuningAlgorithmFromString(suite.tuning->algorithm);
    opt.safety_weight = suite.tuning->safety_weight;
    for (const auto& [name, keys] : suite.tuning->params) {
      if (name == a.estimator) opt.params = keys;
    }
  }
  if (a.evaluations > 0) opt.evaluations = a.evaluations;
  if (!a.algorithm.empty()) opt.algorithm = harness::tuningAlgorithmFromString(a.algorithm);
  if (a.safety_weight_option->count() > 0) opt.safety_weight = a.safety_weight;
  if (!a.params.empty()) opt.params = a.params;
  if (opt.params.empty()) {
    throw InputError(a.suite, 0, "--params",
                     "no parameters to tune for '" + a.estimator +
                         "': give --params or list them under tuning.params in the suite");
  }
  opt.progress = [](const harness::TuningEvaluation& ev) {
    std::string values;
    for (double v : ev.values) values += fmt::format(" {:.4g}", v);
    std::cerr << fmt::format(
        "tune: evaluation {:3d}: objective {:.4f} (best {:.4f}) [{}], {:.1f} s\n", ev.index,
        ev.objective.value, ev.best, values.substr(1), ev.wall_s);
  };
  std::string params;
  for (const auto& p : opt.params) params += (params.empty() ? "" : ",") + p;
  const std::string command = fmt::format(
      "motomu tune {} --estimator {} --params {} --evaluations {} --algorithm {} "
      "--safety-weight {} --seed {} --out {}",
      a.suite, a.estimator, params, opt.evaluations, harness::toString(opt.algorithm),
      opt.safety_weight, opt.seed, a.out);
  // A --params error is the command line's, not the suite file's.
  const harness::TuningResult r = [&] {
    try {
      return harness::tuneEstimator(suite, opt);
    } catch (const InputError& e) {
      if (a.params.empty() || e.file() != a.suite) throw;
      for (const std::string& p : a.params) {
        const std::string key = p.substr(0, p.find('='));
        if (e.key() == key || e.key().rfind("tuning.params", 0) == 0) {
          const std::string msg = e.what();
          const std::size_t at = msg.find("': ");
          throw InputError("command line", 0, "--params " + key,
                           at == std::string::npos ? msg : msg.substr(at + 3));
        }
      }
      throw;
    }
  }();
  YAML::Node config = YAML::Clone(r.tuned_config);
  for (const auto& e : suite.estimators) {
    if (e.name == a.estimator) relocateModelPaths(config, e.file, a.out);
  }
  harness::TuningResult written = r;
  written.tuned_config = config;
  // Both files or neither (one commit step).
  OutputSet files;
  files.addText(a.out, harness::tunedConfigYaml(written, command), "--out");
  if (!a.report.empty()) {
    files.addText(a.report, harness::tuningReportJson(r).dump(2) + "\n", "--report");
  }
  files.commit();
  std::cout << fmt::format("Tuned {} ({}) in {} evaluations ({}, {}), {:.0f} s:\n", r.estimator,
                           r.type, r.history.size(), r.algorithm, r.status, r.wall_s);
  for (std::size_t i = 0; i < r.params.size(); ++i) {
    std::cout << fmt::format("  {} = {:.6g} (default {:.6g}, searched [{:.4g}, {:.4g}]{})\n",
                             r.params[i].key, r.tuned[i], r.params[i].initial, r.params[i].lower,
                             r.params[i].upper, r.params[i].log_scale ? ", log" : "");
  }
  std::cout << fmt::format(
      "Objective (mean delay / window, not converged = 1): train {:.4f} -> {:.4f} ({} cases); "
      "held-out test {:.4f} -> {:.4f} ({} cases)\n",
      r.train_default.value, r.train_tuned.value, r.train_cases, r.test_default.value,
      r.test_tuned.value, r.test_cases);
  std::cout << "Written: " << a.out << (a.report.empty() ? "" : ", " + a.report) << "\n";
  return 0;
}

const CommandRegistrar kRegistrar(45, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand(
      "tune", "Tune an estimator's options on a suite's training part, score on its held-out part");
  sub->add_option("suite", args->suite, "Suite YAML file with training and held-out data")
      ->required();
  sub->add_option("--estimator,-e", args->estimator, "Display name of the estimator in the suite")
      ->required();
  sub->add_option("--params,-p", args->params,
                  "Option keys to search, KEY or KEY=LO:HI (default: the suite's tuning block)")
      ->delimiter(',');
  sub->add_option("--evaluations,-n", args->evaluations,
                  "Objective evaluations, 1..100000 (default: the suite's, else 60)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--algorithm", args->algorithm,
                  "sbplx (default) | bobyqa | neldermead | direct | crs2");
  args->safety_weight_option =
      sub->add_option("--safety-weight", args->safety_weight,
                      "Weight of the over-estimation term, 0..1000 (default: the suite's, else 0)");
  sub->add_option("--seed", args->seed, "Seed of stochastic algorithms (crs2)");
  sub->add_option("--jobs,-j", args->jobs, "Worker processes, 1..1024 (default: number of CPUs)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--out,-o", args->out, "Tuned estimator config (YAML)")->required();
  sub->add_option("--report", args->report, "Tuning report (JSON)");
  return [args]() { return run(*args); };
});

}  // namespace
}  // namespace motomu::cli
