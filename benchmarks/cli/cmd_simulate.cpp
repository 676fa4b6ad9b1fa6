/// @file cmd_simulate.cpp
/// `motomu simulate SCENARIO.yaml --out LOG.csv [--excitation E] [--seed N] [--no-truth]
///  [--scale [front:|rear:]NAME=VALUE]... [--wetness MODEL.yaml]`: runs the scenario's plant simulation (--scale
/// overrides a Magic Formula scaling factor of both or one plant tyre, after the scenario's),
/// writes the measurement log (columns t,T1,T2,ax,omega1,omega2 then the truth columns, %.17g) and
/// prints a one-screen summary. Exit codes: 0 ok (also when a wheelie/stoppie stopped the run: it
/// is printed), 2 bad input.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/simulation/road_signal.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/tyre/tyre.hpp"

namespace {

struct Options {
  std::string scenario;
  std::string out;
  double excitation = 0.0;
  std::int64_t seed = 0;
  CLI::Option* excitation_option = nullptr;
  CLI::Option* seed_option = nullptr;
  bool no_truth = false;
  std::vector<std::string> scales;
  std::string wetness_model;
};

const char* kCommandLine = "command line";

int run(const Options& o) {
  motomu::checkOutputPaths({{o.scenario, "SCENARIO"}, {o.wetness_model, "--wetness"}},
                           {{o.out, "--out"}});
  motomu::Scenario scenario = motomu::Scenario::fromYamlFile(o.scenario);
  // The files the scenario names are inputs too (checked before anything runs).
  motomu::checkOutputPaths({{scenario.bike_file, "SCENARIO's bike"},
                            {scenario.front_tyre_file, "SCENARIO's front_tyre"},
                            {scenario.rear_tyre_file, "SCENARIO's rear_tyre"}},
                           {{o.out, "--out"}});
  if (o.excitation_option->count() > 0) {
    try {
      scenario.setExcitation(o.excitation);
    } catch (const std::invalid_argument& e) {
      throw motomu::InputError(kCommandLine, 0, "--excitation", e.what());
    }
  }
  for (const std::string& spec : o.scales) {
    // [front:|rear:]NAME=VALUE
    std::string which = "both", rest = spec;
    const size_t colon = spec.find(':');
    if (colon != std::string::npos) {
      which = spec.substr(0, colon);
      rest = spec.substr(colon + 1);
    }
    const size_t eq = rest.find('=');
    const std::string name = eq == std::string::npos ? "" : rest.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : rest.substr(eq + 1);
    double v = 0;
    if (name.empty() || !motomu::parseDecimalNumber(value, &v)) {
      throw motomu::InputError(
          kCommandLine, 0, "--scale",
          "expected [front:|rear:]NAME=VALUE (e.g. LKX=0.9), got '" + spec + "'");
    }
    try {
      scenario.setTyreScaling(which, name, v);
    } catch (const std::invalid_argument& e) {
      throw motomu::InputError(kCommandLine, 0, "--scale " + name, e.what());
    }
  }
  if (o.seed_option->count() > 0) scenario.seed = static_cast<std::uint64_t>(o.seed);
  motomu::SimulationResult result = motomu::simulate(scenario);
  if (!o.wetness_model.empty()) {
    // The fender wetness sensor beside the run, classified: wet_class,water_height_mm,
    // wet_confidence,wet_water_probability columns (docs/fusion.md).
    if (scenario.surface.empty()) {
      throw motomu::InputError(o.scenario, 0, "road.segments",
                               "--wetness needs a scenario with road segments (water heights)");
    }
    if (!result.log.hasTruth()) {
      throw motomu::InputError(o.scenario, 0, "", "--wetness: the run produced no truth rows");
    }
    const auto model = motomu::wetness::WetnessModel::fromYamlFile(o.wetness_model);
    std::vector<double> t, v;
    for (std::size_t i = 0; i < result.log.samples.size(); ++i) {
      t.push_back(result.log.samples[i].t);
      v.push_back(result.log.truth[i].vx);
    }
    result.log.conditions = motomu::conditionRows(
        t, motomu::classifyRun(scenario.surface, t, v, model, scenario.seed * 7919u + 17u));
  }
  if (o.no_truth) result.log.truth.clear();
  motomu::writeLogCsv(result.log, o.out);
  std::cout << motomu::formatSummary(scenario, result);
  std::cout << "log        " << o.out << " (" << result.log.samples.size() << " rows"
            << (o.no_truth ? ", no truth columns" : ", with truth columns") << ")\n";
  if (result.stopped_early) {
    std::cerr << "motomu simulate: warning: the run stopped at t = " << result.t_end
              << " s (wheelie/stoppie, see events)\n";
  }
  return 0;
}

motomu::cli::CommandRegistrar reg(20, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "simulate", "Simulate a scenario (plant, manoeuvre, sensors) and write the log CSV");
  auto opts = std::make_shared<Options>();
  sub->add_option("scenario", opts->scenario, "scenario YAML file")->required();
  sub->add_option("--out,-o", opts->out, "measurement log CSV to write")->required();
  opts->excitation_option =
      sub->add_option("--excitation,-e", opts->excitation,
                      "override the manoeuvre's excitation intensity e (0.01..1)");
  opts->seed_option =
      sub->add_option("--seed", opts->seed,
                      "override the scenario's noise seed (0..2147483647, as the scenario's seed)")
          ->check(CLI::Range(std::int64_t{0}, std::int64_t{2147483647}));
  sub->add_option("--scale", opts->scales,
                  "override an MF scaling factor of the plant tyres, [front:|rear:]NAME=VALUE "
                  "(LFZO, LCX, LEX, LKX, LHX, LVX; repeatable; LMUX is the friction schedule)");
  sub->add_option("--wetness", opts->wetness_model,
                  "also simulate the fender wetness sensor on the scenario's road segments and "
                  "write its classes (trained model YAML, e.g. data/wetness/fender.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--no-truth", opts->no_truth,
                "write only t,T1,T2,ax,omega1,omega2 (what a recorded log has)");
  return std::function<int()>([opts] { return run(*opts); });
});

}  // namespace
