/// @file cmd_fit.cpp
/// `motomu fit`: identify Magic Formula parameters from mu-kappa points, or fit the
/// estimators' simplified MF to the full MF over the loads and slips of a scenario
/// (docs/identification.md).
///
///   motomu fit --tir BASE.tir --data POINTS.csv --params LMUX,LKX,... --out FITTED.tir
///       [--report FIT.json] [--loss squared|huber] [--huber-delta D] [--global]
///       [--global-algorithm crs2|mlsl] [--algorithm lm|slsqp|lbfgs|mma] [--starts N]
///       [--seed N] [--bound NAME=LO:HI]... [--max-iterations N] [--global-evaluations N]
///   motomu fit --simplified --scenario SCENARIO.yaml --out SIMPLIFIED.yaml
///       [--excitation E] [--tyres same|own] [--law full|linear|proportional] [--stride N]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/identification/fit_data.hpp"
#include "motomu/identification/mf_fit.hpp"
#include "motomu/identification/simplified_fit.hpp"
#include "motomu/identification/tir_writer.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

namespace id = motomu::identification;
const char* kCommandLine = "command line";

struct Options {
  std::string tir, data, out, report;
  std::vector<std::string> params, bounds;
  std::string loss = "squared", algorithm = "lm", global_algorithm = "crs2";
  double huber_delta = 0.0;
  bool global = false;
  int starts = 4;
  unsigned seed = 1;
  int max_iterations = 200, global_evaluations = 0;
  // --simplified
  bool simplified = false;
  std::string scenario, tyres = "same", law = "full";
  double excitation = 0.0;
  CLI::Option* excitation_option = nullptr;
  int stride = 10;
};

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

double parseDouble(const std::string& text, const std::string& key, const std::string& what) {
  const std::string t = trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
    throw motomu::InputError(kCommandLine, 0, key, "expected " + what + ", got '" + t + "'");
  return v;
}

[[noreturn]] void usage(const std::string& key, const std::string& what) {
  throw motomu::InputError(kCommandLine, 0, key, what);
}

id::MfFitOptions fitOptions(const Options& o) {
  id::MfFitOptions f;
  for (const std::string& p : o.params) {
    const std::string name = trim(p);
    if (name.empty())
      usage("--params", "expected a comma-separated list of names, got an empty one");
    f.parameters.push_back(name);
  }
  for (const std::string& b : o.bounds) {
    const size_t eq = b.find('='), colon = b.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      usage("--bound", "expected NAME=LOWER:UPPER (e.g. LMUX=0.2:1.5), got '" + b + "'");
    const std::string name = trim(b.substr(0, eq));
    const std::string key = "--bound " + name;
    const double lo = parseDouble(b.substr(eq + 1, colon - eq - 1), key, "a lower bound");
    const double hi = parseDouble(b.substr(colon + 1), key, "an upper bound");
    const id::MfParameterInfo* in = id::findMfParameter(name);
    const std::string canonical = in ? in->name : name;
    if (f.bounds.count(canonical)) usage(key, "given twice: expected one --bound per parameter");
    f.bounds[canonical] = {lo, hi};
  }
  if (o.loss == "squared") {
    f.loss = id::LossFunction::kSquared;
  } else if (o.loss == "huber") {
    f.loss = id::LossFunction::kHuber;
  } else {
    usage("--loss", "expected squared or huber, got '" + o.loss + "'");
  }
  if (o.huber_delta != 0.0 && f.loss != id::LossFunction::kHuber)
    usage("--huber-delta", "only with --loss huber");
  f.huber_delta = o.huber_delta;
  if (o.algorithm == "lm") {
    f.local = id::LocalAlgorithm::kLevenbergMarquardt;
  } else if (o.algorithm == "slsqp") {
    f.local = id::LocalAlgorithm::kSlsqp;
  } else if (o.algorithm == "lbfgs") {
    f.local = id::LocalAlgorithm::kLbfgs;
  } else if (o.algorithm == "mma") {
    f.local = id::LocalAlgorithm::kMma;
  } else {
    usage("--algorithm", "expected lm, slsqp, lbfgs or mma, got '" + o.algorithm + "'");
  }
  if (o.global) {
    if (o.global_algorithm == "crs2") {
      f.global = id::GlobalAlgorithm::kCrs2;
    } else if (o.global_algorithm == "mlsl") {
      f.global = id::GlobalAlgorithm::kMlsl;
    } else {
      usage("--global-algorithm", "expected crs2 or mlsl, got '" + o.global_algorithm + "'");
    }
  }
  f.starts = o.starts;
  f.seed = o.seed;
  f.max_iterations = o.max_iterations;
  f.global_evaluations = o.global_evaluations;
  // Option errors name the command-line option, not the options struct.
  try {
    f.validate();
  } catch (const motomu::InputError& e) {
    std::string key = e.key();
    if (key.rfind("parameters", 0) == 0) key = "--params" + key.substr(10);
    if (key.rfind("bounds", 0) == 0) key = "--bound" + key.substr(6);
    if (key == "starts") key = "--starts";
    if (key == "huber_delta") key = "--huber-delta";
    if (key == "max_iterations") key = "--max-iterations";
    if (key == "global_evaluations") key = "--global-evaluations";
    const std::string msg = e.what();
    const size_t at = msg.find("': ");
    throw motomu::InputError(kCommandLine, 0, key,
                             at == std::string::npos ? msg : msg.substr(at + 3));
  }
  return f;
}

std::string reportJson(const Options& o, const id::MfFitResult& r) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  nlohmann::ordered_json order = nlohmann::ordered_json::array();
  for (const id::FittedParameter& p : r.parameters) {
    params[p.name] = {
        {"value", p.value}, {"ci95", {p.ci95_lower, p.ci95_upper}}, {"std_error", p.std_error},
        {"start", p.start}, {"bounds", {p.lower, p.upper}},         {"at_bound", p.at_bound}};
    order.push_back(p.name);
  }
  j["params"] = params;
  nlohmann::ordered_json corr = nlohmann::ordered_json::array();
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) row.push_back(r.correlation(a, b));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["order"] = order;
  j["rmse"] = r.rmse;
  j["target"] = id::toString(r.target);
  j["points"] = r.points;
  j["algorithm"] = r.algorithm;
  j["status"] = r.status;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["loss"] = id::toString(r.loss);
  j["huber_delta"] = r.huber_delta;
  j["residual_scale"] = r.residual_scale;
  j["t_quantile"] = r.t_quantile;
  j["min_eigenvalue_ratio"] = r.min_eigenvalue_ratio;
  j["warnings"] = r.warnings;
  j["base"] = o.tir;
  j["data"] = o.data;
  j["fitted"] = o.out;
  return j.dump(2) + "\n";
}

int runFit(const Options& o) {
  if (o.tir.empty()) usage("--tir", "expected the base .tir file (--tir BASE.tir)");
  if (o.data.empty()) usage("--data", "expected the points file (--data POINTS.csv)");
  if (o.params.empty()) usage("--params", "expected the parameters to fit (--params LMUX,LKX)");
  if (o.out.empty()) usage("--out", "expected the output file (--out FITTED.tir)");
  motomu::checkOutputPaths({{o.tir, "--tir"}, {o.data, "--data"}},
                           {{o.out, "--out"}, {o.report, "--report"}});
  const id::MfFitOptions options = fitOptions(o);
  const motomu::MfTyre base = motomu::MfTyre::fromFile(o.tir);
  const id::FitData data = id::readFitData(o.data);
  const id::MfFitResult r = id::fitMagicFormula(base, data, options);

  std::map<std::string, double> values;
  std::string names;
  for (const id::FittedParameter& p : r.parameters) {
    values[p.name] = p.value;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  char rmse[64];
  std::snprintf(rmse, sizeof rmse, "%.6g", r.rmse);
  const std::string fitted = id::fittedTirFromFile(
      o.tir, values,
      "motomu fit: " + names + " fitted to " + o.data + " (" + std::to_string(r.points) +
          " points, RMSE " + rmse + (r.target == id::FitTarget::kForce ? " N" : "") + ", " +
          r.algorithm + "); base " + o.tir);
  // The fitted file goes through the reader `motomu tyre` and the estimators use (its plausible
  // ranges, the finite-grid check) before anything is written.
  try {
    motomu::MfTyre::fromTir(motomu::parseTirText(fitted, o.out));
  } catch (const std::exception& e) {  // InputError, or invalid_argument of the model
    throw motomu::InputError(o.out, 0, "--out",
                             std::string("the fitted tyre would not be readable (check --bound), "
                                         "nothing written: ") +
                                 e.what());
  }
  // FITTED.tir and FIT.json in one commit step: both or neither.
  motomu::OutputSet files;
  files.addText(o.out, fitted, "--out");
  if (!o.report.empty()) files.addText(o.report, reportJson(o, r), "--report");
  files.commit();

  std::printf("%-6s %14s %14s %14s %14s\n", "param", "start", "value", "ci95_low", "ci95_high");
  for (const id::FittedParameter& p : r.parameters)
    std::printf("%-6s %14.6g %14.6g %14.6g %14.6g%s\n", p.name.c_str(), p.start, p.value,
                p.ci95_lower, p.ci95_upper, p.at_bound ? "  (at bound)" : "");
  std::printf("points %d, RMSE %.6g %s, %s, loss %s, status %s, %d iterations\n", r.points, r.rmse,
              r.target == id::FitTarget::kForce ? "N" : "(mu)", r.algorithm.c_str(),
              id::toString(r.loss), r.status.c_str(), r.iterations);
  for (const std::string& w : r.warnings)
    std::fprintf(stderr, "motomu fit: warning: %s\n", w.c_str());
  return 0;
}

void writeSimplified(std::ostream& out, const char* indent, const motomu::SimplifiedMf& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%sstiffness_law: %s\n%sc: %.17g\n%se_drive: %.17g\n%se_brake: %.17g\n"
                "%sfz0: %.17g\n%skx1: %.17g\n%skx2: %.17g\n%skx3: %.17g\n%slkx: %.17g\n",
                indent, motomu::toString(s.stiffness_law), indent, s.c, indent, s.e_drive, indent,
                s.e_brake, indent, s.fz0, indent, s.kx1, indent, s.kx2, indent, s.kx3, indent,
                s.lkx);
  out << buf;
}

int runSimplified(const Options& o, const std::string& command) {
  if (o.scenario.empty())
    usage("--scenario", "expected --scenario SCENARIO.yaml with --simplified");
  if (o.out.empty()) usage("--out", "expected the output file (--out SIMPLIFIED.yaml)");
  if (!o.tir.empty() || !o.data.empty())
    usage("--simplified", "takes the tyres from the scenario: no --tir or --data");
  motomu::checkOutputPaths({{o.scenario, "--scenario"}},
                           {{o.out, "--out"}, {o.report, "--report"}});
  // --params with --simplified: the coefficients fitted (the others stay the .tir's).
  id::SimplifiedFitOptions fit_options;
  if (!o.params.empty()) {
    fit_options.parameters.clear();
    for (const std::string& name : o.params) {
      const std::optional<id::SimplifiedParameter> p = id::simplifiedParameterFromString(name);
      if (!p)
        usage(
            "--params",
            "with --simplified expected some of c,e_drive,e_brake,kx1,kx2,kx3, got '" + name + "'");
      fit_options.parameters.push_back(*p);
    }
    try {
      fit_options.validate();
    } catch (const std::invalid_argument& e) {
      usage("--params", e.what());
    }
  }
  if (o.tyres != "same" && o.tyres != "own")
    usage("--tyres",
          "expected same (one simplified MF for both wheels, from the rear tyre) or "
          "own (each wheel its own), got '" +
              o.tyres + "'");
  if (o.stride < 1) usage("--stride", "expected a sample stride >= 1");
  motomu::SimplifiedMfOptions mo;
  if (o.law == "full") {
    mo.stiffness_law = motomu::SlipStiffnessLaw::kFull;
  } else if (o.law == "linear") {
    mo.stiffness_law = motomu::SlipStiffnessLaw::kLinear;
  } else if (o.law == "proportional") {
    mo.stiffness_law = motomu::SlipStiffnessLaw::kProportional;
  } else {
    usage("--law", "expected full, linear or proportional, got '" + o.law + "'");
  }
  motomu::Scenario sc = motomu::Scenario::fromYamlFile(o.scenario);
  motomu::checkOutputPaths({{sc.bike_file, "--scenario's bike"},
                            {sc.front_tyre_file, "--scenario's front_tyre"},
                            {sc.rear_tyre_file, "--scenario's rear_tyre"}},
                           {{o.out, "--out"}, {o.report, "--report"}});
  if (o.excitation_option->count() > 0) {
    try {
      sc.setExcitation(o.excitation);
    } catch (const std::invalid_argument& e) {
      usage("--excitation", e.what());
    }
  }
  const motomu::SimulationResult sim = motomu::simulateTruth(sc);
  id::SimplifiedFitSet front{"front", sc.front_tyre, sim.mu_reference,
                             id::visitedPoints(sim.log.truth, 1, o.stride)};
  id::SimplifiedFitSet rear{"rear", sc.rear_tyre, sim.mu_reference,
                            id::visitedPoints(sim.log.truth, 2, o.stride)};
  // Ten points per fitted coefficient at least, on each wheel: fewer (a stride near the log's
  // length) would fit the coefficients to noise.
  const std::size_t needed = 10 * fit_options.parameters.size();
  for (const id::SimplifiedFitSet* set : {&front, &rear}) {
    if (set->points.size() < needed)
      usage("--stride", "every " + std::to_string(o.stride) + "th sample leaves " +
                            std::to_string(set->points.size()) + " points on the " + set->name +
                            " wheel: expected at least " + std::to_string(needed) +
                            " (10 per fitted coefficient); use a smaller stride");
  }
  std::ostringstream out;  // written at the end through the atomic writer
  out << "# " << command << "\n# simplified MF fitted to the full MF over the loads and slips of "
      << o.scenario << " (mu_max reference " << sim.mu_reference << ")\n";
  auto report = [&](const char* what, const id::SimplifiedFitResult& r) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "# %s: %d points, |mu error| rms %.4f -> %.4f, max %.4f -> %.4f (%s, %d "
                  "iterations)\n",
                  what, r.points, r.rms_before, r.rms_after, r.max_before, r.max_after,
                  r.status.c_str(), r.iterations);
    out << buf;
    std::printf("%s", buf + 2);
    for (id::SimplifiedParameter k : r.kept) {
      out << "#   " << id::toString(k) << " kept at the start value (no points that identify it)\n";
      std::printf("  %s kept at the start value (no points that identify it)\n", id::toString(k));
    }
  };
  if (o.tyres == "same") {
    const motomu::SimplifiedMf start = motomu::SimplifiedMf::fromTyre(sc.rear_tyre, mo);
    const id::SimplifiedFitResult r = id::fitSimplifiedMf(start, {front, rear}, fit_options);
    report("both wheels (same_tyres: true)", r);
    out << "same_tyres: true\nsimplified_mf:\n";
    writeSimplified(out, "  ", r.fitted);
  } else {
    const id::SimplifiedFitResult rf = id::fitSimplifiedMf(
        motomu::SimplifiedMf::fromTyre(sc.front_tyre, mo), {front}, fit_options);
    const id::SimplifiedFitResult rr =
        id::fitSimplifiedMf(motomu::SimplifiedMf::fromTyre(sc.rear_tyre, mo), {rear}, fit_options);
    report("front", rf);
    report("rear", rr);
    out << "same_tyres: false\nfront:\n";
    writeSimplified(out, "  ", rf.fitted);
    out << "rear:\n";
    writeSimplified(out, "  ", rr.fitted);
  }
  motomu::writeFileAtomically(o.out, out.str(), "--out");
  return 0;
}

motomu::cli::CommandRegistrar reg(15, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "fit",
      "Fit Magic Formula parameters to mu-kappa points (.tir out), or the simplified MF "
      "to the full MF over a scenario (--simplified)");
  auto o = std::make_shared<Options>();
  sub->add_option("--tir", o->tir, "base .tir file (the parameters not fitted)");
  sub->add_option("--data", o->data,
                  "points CSV: Fz,kappa and Fx or mu; optional gamma,Vx,P,weight");
  sub->add_option("--params", o->params,
                  "parameters to fit, e.g. LMUX,LKX,PKX1 (--simplified: of "
                  "c,e_drive,e_brake,kx1,kx2,kx3; default e_drive,e_brake,kx1,kx2,kx3)")
      ->delimiter(',');
  sub->add_option("--out,-o", o->out, "FITTED.tir (or SIMPLIFIED.yaml with --simplified)");
  sub->add_option("--report", o->report, "FIT.json: values, 95 % intervals, correlation, RMSE");
  sub->add_option("--loss", o->loss, "squared | huber")->capture_default_str();
  sub->add_option("--huber-delta", o->huber_delta,
                  "Huber threshold in the data unit (0 = 1.345 x robust scale)")
      ->capture_default_str();
  sub->add_flag("--global", o->global, "global stage (NLopt) before the local fit");
  sub->add_option("--global-algorithm", o->global_algorithm, "crs2 | mlsl")->capture_default_str();
  sub->add_option("--algorithm", o->algorithm, "local: lm | slsqp | lbfgs | mma")
      ->capture_default_str();
  sub->add_option("--starts", o->starts, "local starts without --global")->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the random starts / global stage")
      ->capture_default_str();
  sub->add_option("--bound", o->bounds, "NAME=LOWER:UPPER replacing a default bound (repeatable)");
  sub->add_option("--max-iterations", o->max_iterations, "per local run")->capture_default_str();
  sub->add_option("--global-evaluations", o->global_evaluations, "0 = 500 per parameter")
      ->capture_default_str();
  sub->add_flag("--simplified", o->simplified,
                "fit the estimators' simplified MF to the scenario's full-MF tyres");
  sub->add_option("--scenario", o->scenario, "--simplified: scenario whose loads and slips count");
  o->excitation_option =
      sub->add_option("--excitation", o->excitation, "--simplified: override the excitation e");
  sub->add_option("--tyres", o->tyres, "--simplified: same | own")->capture_default_str();
  sub->add_option("--law", o->law, "--simplified: full | linear | proportional")
      ->capture_default_str();
  sub->add_option("--stride", o->stride, "--simplified: use every N-th logged sample")
      ->capture_default_str();
  return std::function<int()>([o] {
    if (o->simplified) {
      std::string c = "motomu fit --simplified --scenario " + o->scenario + " --tyres " + o->tyres +
                      " --law " + o->law + " --stride " + std::to_string(o->stride);
      if (o->excitation_option->count() > 0) c += " --excitation " + std::to_string(o->excitation);
      if (!o->params.empty()) {
        c += " --params ";
        for (std::size_t i = 0; i < o->params.size(); ++i) c += (i ? "," : "") + o->params[i];
      }
      return runSimplified(*o, c + " --out " + o->out);
    }
    return runFit(*o);
  });
});

}  // namespace
