/// @file cmd_merge.cpp
/// `motomu merge DIR... [--out DIR]`: combines the shard files (DIR/cases/*.jsonl) of
/// `motomu run --shard K/N` runs into the outputs of one run.
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/runner.hpp"

namespace motomu::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
  bool no_figures = false;
  std::string figure_format = "png";
};

int merge(const MergeArgs& a) {
  const std::string out_dir = a.out.empty() ? a.inputs.front() : a.out;
  // No report file of the output directory may be one of the shard files read.
  std::vector<NamedPath> inputs, outputs;
  for (const std::string& in : a.inputs) inputs.push_back({in, "DIRS"});
  for (const char* name : {"summary.json", "comparison.csv", "comparison_steps.csv",
                           "comparison_sweep.csv", "comparison.md", "comparison.tex"}) {
    outputs.push_back(
        {(std::filesystem::path(out_dir) / name).string(), std::string("--out ") + name});
  }
  checkOutputPaths(inputs, outputs);
  const harness::RunOutput out =
      harness::mergeShards(a.inputs, out_dir, !a.no_figures, a.figure_format);
  for (const auto& w : out.warnings) std::cerr << "motomu: warning: " << w << "\n";
  std::cout << harness::comparisonMarkdown(out.summary) << "\n";
  std::cout << "Merged " << out.results.size() << " cases. Outputs in " << out_dir
            << ": summary.json, comparison.{csv,md,tex}, traces/, figures/\n";
  return 0;
}

const CommandRegistrar kRegistrar(50, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub =
      app.add_subcommand("merge", "Combine the shards of `motomu run --shard K/N` into one report");
  sub->add_option("dirs", args->inputs, "Run directories (with cases/*.jsonl) or shard files")
      ->required();
  sub->add_option("--out,-o", args->out, "Output directory (default: the first input)");
  sub->add_flag("--no-figures", args->no_figures, "Skip the gnuplot figures");
  sub->add_option("--figure-format", args->figure_format,
                  "png (default) | svg | pdf: the figures' format (vector for papers)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  return [args]() { return merge(*args); };
});

}  // namespace
}  // namespace motomu::cli
