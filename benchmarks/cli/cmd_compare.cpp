/// @file cmd_compare.cpp
/// `motomu compare LOG [--format DESCRIPTION.yaml] --estimators a,b,c | --config A.yaml ...
/// [--bike BIKE.yaml --front-tyre F.tir --rear-tyre R.tir] --out DIR [--jobs N]`: several
/// estimators over one recorded log, each in a worker process (harness::compareEstimators),
/// into DIR:
///   estimates.csv   t,T1,T2,ax,utilisation[,wet_class][,mu_max] and mu_hat_NAME,mu_sigma_NAME
///                   per estimator, one row per sample (mu_max: the log's truth)
///   metrics.csv     per estimator: steps, converged, delays, over-estimation, RMSE, update
///                   time, status counts (metric fields empty without truth columns)
///   steps.csv       per estimator and friction step: delay, first entry, over-estimation
///   metrics.md      both tables in Markdown
///   estimates.png   (or .svg, .pdf: --figure-format) mu_hat with its ±sigma band per estimator (and the truth), |a_x|/g, the
///                   torques, the wetness class when the log has it (gnuplot; --no-figure
///                   skips it; DIR/gnuplot.log keeps gnuplot's output)
/// The tables are written together (atomically) after every replay succeeded; the figure
/// after them. Exit codes: 0 ok, 2 bad input (log, description, config, model file, an output
/// that names an input: file, line and key named), 1 an estimator failing on the log.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "common_options.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/compare.hpp"
#include "motomu/harness/replay.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"

namespace motomu::cli {
namespace {

namespace fs = std::filesystem;

struct CompareArgs : ModelFileArgs {
  std::string log;
  std::string format;
  std::vector<std::string> estimators;  ///< shipped names
  std::vector<std::string> configs;     ///< config files
  std::string out;
  int jobs = 0;
  bool no_figure = false;
  std::string figure_format = "png";
  bool quiet = false;
};

/// The files compare writes into DIR, with the option text the output guard names.
struct CompareOutputs {
  std::string samples, metrics, steps, markdown, figure, gnuplot_log;
  CompareOutputs(const std::string& dir, const std::string& figure_format)
      : samples(path(dir, "estimates.csv")),
        metrics(path(dir, "metrics.csv")),
        steps(path(dir, "steps.csv")),
        markdown(path(dir, "metrics.md")),
        figure(path(dir, ("estimates." + figure_format).c_str())),
        gnuplot_log(path(dir, "gnuplot.log")) {}
  std::vector<NamedPath> named() const {
    return {{samples, "--out estimates.csv"},
            {metrics, "--out metrics.csv"},
            {steps, "--out steps.csv"},
            {markdown, "--out metrics.md"},
            {figure, "--out estimates." + fs::path(figure).extension().string().substr(1)},
            {gnuplot_log, "--out gnuplot.log"}};
  }
  static std::string path(const std::string& dir, const char* name) {
    return (fs::path(dir) / name).string();
  }
};

int run(const CompareArgs& a) {
  if (a.estimators.empty() && a.configs.empty()) {
    throw InputError("command line", 0, "--estimators/--config",
                     "name at least one estimator (--estimators ekf,mhe or --config FILE; "
                     "`motomu estimators` lists the shipped ones)");
  }
  checkModelFiles(a);
  // Every input by path: the configs of the shipped names first, in the order given.
  std::vector<std::string> config_paths;
  for (const std::string& name : a.estimators) config_paths.push_back(estimatorConfigPath(name));
  for (const std::string& c : a.configs) config_paths.push_back(c);
  std::vector<NamedPath> inputs = {{a.log, "LOG"},
                                   {a.format, "--format"},
                                   {a.bike, "--bike"},
                                   {a.front_tyre, "--front-tyre"},
                                   {a.rear_tyre, "--rear-tyre"}};
  for (const std::string& c : config_paths) inputs.push_back({c, "--config"});
  const CompareOutputs out(a.out, harness::figureExtension(a.figure_format));
  checkOutputPaths(inputs, out.named());

  const MeasurementLog log =
      a.format.empty() ? readLogCsv(a.log) : importLog(a.log, LogFormat::fromYamlFile(a.format));
  std::vector<harness::LoadedEstimator> estimators;
  for (const std::string& c : config_paths) {
    estimators.push_back(harness::loadEstimator(c, {a.bike, a.front_tyre, a.rear_tyre}));
    harness::requireRoadConditions(*estimators.back().estimator, log, a.log);
    if (a.quiet) continue;
    for (const EstimatorModel& m : estimators.back().models) {
      std::cerr << "motomu compare: " << estimators.back().name << ": model: " << m.describe()
                << "\n";
    }
  }
  const int jobs = a.jobs > 0 ? a.jobs : defaultJobs();
  const harness::Comparison comparison = harness::compareEstimators(log, estimators, jobs);

  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw InputError(a.out, 0, "--out", "cannot create the directory: " + ec.message());
  OutputSet files;
  files.addText(out.samples, harness::comparisonSamplesCsv(comparison), "--out");
  files.addText(out.steps, harness::comparisonWindowsCsv(comparison), "--out");
  files.addText(out.metrics, harness::comparisonSummaryCsv(comparison), "--out");
  const std::string markdown =
      harness::comparisonMarkdown(comparison, fs::path(a.log).filename().string());
  files.addText(out.markdown, markdown, "--out");
  files.commit();

  std::string figure_note;
  if (!a.no_figure) {
    fs::remove(out.gnuplot_log, ec);
    // Rendered beside the figure and renamed when gnuplot succeeded: no half-drawn PNG.
    const std::string tmp = out.figure + ".tmp";
    const std::string warning =
        harness::plotComparison(comparison, out.samples, tmp, out.gnuplot_log, a.figure_format);
    if (warning.empty()) {
      fs::rename(tmp, out.figure, ec);
      if (ec) throw InputError(out.figure, 0, "--out", "cannot write the file: " + ec.message());
      figure_note = ", " + fs::path(out.figure).filename().string();
    } else {
      fs::remove(tmp, ec);
      std::cerr << "motomu: warning: " << warning << "\n";
    }
  }
  if (a.quiet) return 0;
  std::cout << markdown << "\n";
  std::cout << "Outputs in " << a.out << ": estimates.csv, metrics.csv, steps.csv, metrics.md"
            << figure_note << "\n";
  return 0;
}

const CommandRegistrar kRegistrar(32, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Replay one recorded log through several estimators: side-by-side estimates, "
      "a figure and, with truth columns, the per-step metrics");
  sub->add_option("log", args->log,
                  "Measurement log CSV: t [s], T1 front and T2 rear wheel torque [N m, < 0 "
                  "braking], ax [m/s^2], omega1, omega2 wheel speeds [rad/s]; truth columns "
                  "(mu_max [-]) are scored, never shown to the estimators")
      ->required();
  sub->add_option("--format,-f", args->format,
                  "Log description YAML: read LOG as a logger CSV (docs/log_import.md)");
  sub->add_option("--estimators,-e", args->estimators,
                  "Shipped estimators by name, comma-separated (benchmarks/estimators/NAME.yaml; "
                  "`motomu estimators` lists them)")
      ->delimiter(',');
  sub->add_option("--config,-c", args->configs,
                  "Estimator config YAML (repeat for several; after the --estimators ones)");
  addModelFileOptions(sub, args.get(), "every estimator");
  sub->add_option("--out,-o", args->out, "Output directory (created if missing)")->required();
  sub->add_option("--jobs,-j", args->jobs,
                  "Worker processes, 1..1024 (default: number of CPUs; at most one per estimator)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--no-figure", args->no_figure, "Skip the gnuplot figure");
  sub->add_option("--figure-format", args->figure_format,
                  "png (default) | svg | pdf: the figure's format (vector for papers)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  sub->add_flag("--quiet,-q", args->quiet, "No model lines, no tables on stdout");
  return [args]() { return run(*args); };
});

}  // namespace
}  // namespace motomu::cli
