#pragma once
/// @file report.hpp
/// Exporters: summary.json, comparison tables (CSV, Markdown, LaTeX booktabs), reference traces
/// and gnuplot figures. Tables are rendered from the summary alone, so a summary read back from
/// disk renders the same tables.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motomu/harness/results.hpp"

namespace motomu::harness {

/// Writes `summary` (2-space indented JSON) to `path`.
void writeSummaryJson(const std::string& path, const nlohmann::ordered_json& summary);
/// Reads a summary.json back (InputError on a malformed file).
nlohmann::ordered_json readSummaryJson(const std::string& path);

/// One row per estimator: threshold, delays, converged fraction, RMSE, update time, failures.
std::string comparisonCsv(const nlohmann::ordered_json& summary);
/// Per step and estimator (long format): delay median/max, first entry, converged fraction.
std::string stepsCsv(const nlohmann::ordered_json& summary);
/// Per grid value and estimator: converged fraction and median delay.
std::string sweepCsv(const nlohmann::ordered_json& summary);
/// Markdown: the comparison table, the per-step delay table and the sweep table.
std::string comparisonMarkdown(const nlohmann::ordered_json& summary);
/// LaTeX (booktabs): the comparison table and the per-step delay table.
std::string comparisonLatex(const nlohmann::ordered_json& summary);

/// Writes the trace of a reference case as CSV:
/// t,mu_max,mu_hat,mu_sigma,mu1,mu2,T1,T2,lambda_mux,excitation.
/// The text writeTraceCsv writes.
std::string traceCsv(const std::vector<TraceRow>& trace);
void writeTraceCsv(const std::string& path, const std::vector<TraceRow>& trace);

/// What the figures of a run draw.
struct FigureOptions {
  /// Draw the slip stiffness panel (k, LKX) below estimates.png: set when a traced estimator
  /// estimates k (writeReport: a finite k_1 in a trace); without one the panel would be empty.
  bool stiffness_panel = true;
  /// "png" (default), "svg" or "pdf": the gnuplot terminal and the files' extension
  /// (scripts/figure_terminal.gp).
  std::string format = "png";
};

/// Checks a figure format (png | svg | pdf) and returns it as the files' extension.
/// @throws InputError (key --figure-format) for another one.
std::string figureExtension(const std::string& format);

/// Writes figure data to DIR/figures/data and renders DIR/figures/*.FORMAT with the gnuplot
/// scripts scripts/plot_*.gp (their output in DIR/figures/gnuplot.log). Returns the warnings
/// (gnuplot missing or failing); figures are never a reason to fail the run.
std::vector<std::string> writeFigures(const std::string& dir, const RunInfo& info,
                                      const nlohmann::ordered_json& summary,
                                      const FigureOptions& options = {});

/// Runs `gnuplot -e VARS SCRIPT` with its output appended to `log`. Returns an empty string
/// or a warning (script missing, gnuplot not installed, gnuplot failed).
std::string runGnuplot(const std::string& vars, const std::string& script,
                       const std::filesystem::path& log);

/// What prepareOutputDirectory does with the shard files already in DIR/cases/.
enum class StaleShards {
  kKeep,       ///< keep them (merge; `run --shard K/N` removes those of another N itself)
  kRemoveAll,  ///< remove them (an unsharded run replaces the whole run)
};

/// Who else may write into a run directory at the same time.
enum class DirectoryLock {
  kExclusive,  ///< nobody (a run, a merge)
  kShared,     ///< other shards of the same run (`run --shard K/N`, array jobs), not a run
};

/// A lock on a run directory (flock of DIR/cases/.lock), held until destroyed; the system
/// releases it when the process ends in any way (a signal, SIGKILL), so it never goes stale.
class OutputDirectoryLock {
 public:
  OutputDirectoryLock() = default;
  OutputDirectoryLock(const std::string& dir, DirectoryLock mode);
  ~OutputDirectoryLock();
  OutputDirectoryLock(OutputDirectoryLock&& other) noexcept;
  OutputDirectoryLock& operator=(OutputDirectoryLock&& other) noexcept;
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Checks DIR before any case runs and clears the outputs of an earlier run: DIR must be a
/// directory that can be created and written, either new, empty, or an earlier run's (with
/// cases/); a non-empty directory without cases/ is refused (nothing of the user's is
/// deleted). Then locks it (`lock`): a second run or merge on the same DIR while the first is
/// writing is refused, before it clears anything. Removes summary.json, comparison*.{csv,md,
/// tex}, traces/*.csv and figures/ (a killed run then leaves no complete-looking report of
/// another run). Throws InputError naming DIR (key --out). Keep the returned lock until the
/// report is written.
[[nodiscard]] OutputDirectoryLock prepareOutputDirectory(
    const std::string& dir, StaleShards shards, DirectoryLock lock = DirectoryLock::kExclusive);

/// Writes every output of a run into `dir`: summary.json, comparison.{csv,md,tex},
/// comparison_steps.csv, comparison_sweep.csv, `traces/<estimator>.csv`, figures/*.FORMAT
/// (`figure_format`: png | svg | pdf). Returns the figure warnings.
std::vector<std::string> writeReport(const std::string& dir, const RunInfo& info,
                                     const std::vector<CaseResult>& results,
                                     const nlohmann::ordered_json& summary, bool figures = true,
                                     const std::string& figure_format = "png");

}  // namespace motomu::harness
