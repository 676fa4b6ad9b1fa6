/// @file cmd_run.cpp
/// `motomu run [SUITE.yaml] --out DIR [--seeds N] [--jobs N] [--quick] [--shard K/N]`:
/// runs a benchmark suite and writes summary.json, comparison.{csv,md,tex}, traces/, figures/.

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "command.hpp"
#include "common_options.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"

namespace motomu::cli {
namespace {

struct RunArgs {
  std::string suite;
  std::string out;
  int seeds = 0;
  int jobs = 0;
  bool quick = false;
  std::string shard;
  std::string part = "all";
  bool no_figures = false;
  std::string figure_format = "png";
};

/// The files of a report in `dir` (harness::writeReport), as outputs of --out.
std::vector<NamedPath> reportFiles(const std::string& dir) {
  std::vector<NamedPath> files;
  for (const char* name : {"summary.json", "comparison.csv", "comparison_steps.csv",
                           "comparison_sweep.csv", "comparison.md", "comparison.tex"}) {
    files.push_back({(std::filesystem::path(dir) / name).string(), std::string("--out ") + name});
  }
  return files;
}

void parseShard(const std::string& text, int* k, int* n) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t pos = 0;
    *k = std::stoi(text.substr(0, slash), &pos);
    if (pos != slash) throw std::invalid_argument("k");
    const std::string rest = text.substr(slash + 1);
    *n = std::stoi(rest, &pos);
    if (pos != rest.size()) throw std::invalid_argument("n");
  } catch (const std::exception&) {
    throw InputError("", 0, "--shard", "expected K/N (e.g. 3/8), got '" + text + "'");
  }
  if (*n < 1 || *k < 1 || *k > *n) {
    throw InputError("", 0, "--shard", "expected 1 <= K <= N, got '" + text + "'");
  }
}

int run(const RunArgs& a) {
  const std::string path = a.suite.empty() ? dataPath("benchmarks/suites/paper.yaml") : a.suite;
  if (!a.out.empty()) checkOutputPaths({{path, "SUITE"}}, reportFiles(a.out));
  harness::Suite suite = harness::Suite::fromFile(path);
  if (a.part != "all") {
    suite = suite.part(a.part == "train" ? harness::SuitePart::kTrain : harness::SuitePart::kTest);
  }
  if (a.quick) suite.applyQuick();
  if (a.seeds > 0) suite.setSeeds(a.seeds);
  harness::RunOptions opt;
  opt.out_dir = a.out.empty() ? "results/" + suite.name : a.out;
  // The files the suite names are inputs too: no report file may replace one.
  std::vector<NamedPath> inputs = {{path, "SUITE"}};
  for (const auto& e : suite.estimators) inputs.push_back({e.file, "SUITE's estimator " + e.name});
  for (const auto& sc : suite.scenarios) inputs.push_back({sc, "SUITE's scenario"});
  checkOutputPaths(inputs, reportFiles(opt.out_dir));
  opt.jobs = a.jobs > 0 ? a.jobs : defaultJobs();
  if (!a.shard.empty()) parseShard(a.shard, &opt.shard_k, &opt.shard_n);
  opt.progress = isatty(STDERR_FILENO) != 0;
  opt.figures = !a.no_figures;
  opt.figure_format = a.figure_format;
  const harness::RunOutput out = harness::runSuite(suite, opt);
  for (const auto& w : out.warnings) std::cerr << "motomu: warning: " << w << "\n";
  if (opt.shard_n > 1) {
    std::cout << "Shard " << opt.shard_k << "/" << opt.shard_n << ": " << out.results.size()
              << " cases in " << out.wall_time_s << " s, written to " << out.shard_file
              << "\nCombine all shards with: motomu merge DIR... --out OUT\n";
    return 0;
  }
  std::cout << harness::comparisonMarkdown(out.summary) << "\n";
  std::cout << "Wall time " << out.wall_time_s << " s with " << opt.jobs << " job(s).\n";
  std::cout << "Outputs in " << opt.out_dir
            << ": summary.json, comparison.{csv,md,tex}, traces/, figures/\n";
  return 0;
}

const CommandRegistrar kRegistrar(40, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "Run a benchmark suite (default benchmarks/suites/paper.yaml) and write the report");
  sub->add_option("suite", args->suite, "Suite YAML file (default: the paper suite)");
  sub->add_option("--out,-o", args->out, "Output directory (default: results/SUITE_NAME)");
  sub->add_option("--seeds", args->seeds, "Override the number of Monte-Carlo seeds (1..100000)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--jobs,-j", args->jobs, "Worker processes, 1..1024 (default: number of CPUs)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--quick", args->quick, "Smoke profile: 2 seeds, sweep {0.4, 0.6, 0.8}");
  sub->add_option("--shard", args->shard,
                  "Run only shard K of N (K/N, 1-based) and write DIR/cases/shard-K-of-N.jsonl");
  sub->add_flag("--no-figures", args->no_figures, "Skip the gnuplot figures");
  sub->add_option("--figure-format", args->figure_format,
                  "png (default) | svg | pdf: the figures' format (vector for papers)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  sub->add_option("--part", args->part,
                  "all (default) | train | test: the suite's training or held-out part "
                  "(scenario roles, holdout_seeds)")
      ->check(CLI::IsMember({"all", "train", "test"}));
  return [args]() { return run(*args); };
});

}  // namespace
}  // namespace motomu::cli
