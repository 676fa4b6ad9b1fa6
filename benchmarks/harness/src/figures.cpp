/// @file figures.cpp
/// Figure data files (plain whitespace-separated tables in DIR/figures/data) and their
/// rendering with gnuplot (png, svg or pdf: scripts/figure_terminal.gp) through the scripts in
/// scripts/plot_*.gp.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/path_checks.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/harness/report.hpp"

namespace motomu::harness {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

std::string num(const json& v) {
  if (v.is_null()) return "?";
  return fmt::format("{:.10g}", v.get<double>());
}

void writeText(const fs::path& path, const std::string& text) {
  writeFileAtomically(path.string(), text);
}

}  // namespace

std::string runGnuplot(const std::string& vars, const std::string& script, const fs::path& log) {
  if (!pathExists(script)) return "gnuplot script missing: " + script;
  const pid_t pid = fork();
  if (pid < 0) return "fork failed for gnuplot";
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execlp("gnuplot", "gnuplot", "-e", vars.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return "gnuplot not found: no figures (install gnuplot-nox)";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "gnuplot failed on " + script + " (see " + log.string() + ")";
  }
  return "";
}

namespace {

std::string gpString(const std::string& s) { return "'" + s + "'"; }

}  // namespace

namespace {

/// The output places and the estimator names every figure uses.
struct FigureContext {
  fs::path dir, fig, data, log;
  std::vector<std::string> names;
  std::string name_list;  ///< the names, space-separated (for gnuplot)
  FigureOptions options;
  std::string ext;  ///< the files' extension (the format)
  /// The variables every script takes: the format and the directory of figure_terminal.gp.
  std::string common() const {
    return "; format='" + options.format + "'; scriptdir='" + dataPath("scripts") + "'";
  }
  std::string script(const std::string& name) const {
    return dataPath("scripts/plot_" + name + ".gp");
  }
};

/// Fig. 1: mu-kappa curves, one column per (tyre, lambda_mux).
std::string plotTyreCurves(const FigureContext& f, const RunInfo& info, const json& /*summary*/) {
  if (info.tyre_curves.empty()) return "";
  std::ostringstream out;
  out << "kappa";
  for (const auto& c : info.tyre_curves) {
    out << " \"" << c.tyre << fmt::format(", λμx = {:.2f}", c.lambda_mux) << "\"";
  }
  out << "\n";
  for (std::size_t i = 0; i < info.tyre_curves.front().kappa.size(); ++i) {
    out << fmt::format("{:.6g}", info.tyre_curves.front().kappa[i]);
    for (const auto& c : info.tyre_curves) out << fmt::format(" {:.8g}", c.mu[i]);
    out << "\n";
  }
  writeText(f.data / "tyre_curves.dat", out.str());
  const std::string vars = "datafile=" + gpString((f.data / "tyre_curves.dat").string()) +
                           "; outfile=" + gpString((f.fig / ("tyre_curves." + f.ext)).string()) +
                           fmt::format("; ncurves={}", info.tyre_curves.size());
  return runGnuplot(vars + f.common(), f.script("tyre_curves"), f.log);
}

/// Fig. 2 (bottom): estimates of every estimator against the truth, from the traces.
std::string plotEstimates(const FigureContext& f, const RunInfo& info, const json& /*summary*/) {
  const std::string vars = "tracedir=" + gpString((f.dir / "traces").string()) +
                           "; outfile=" + gpString((f.fig / ("estimates." + f.ext)).string()) +
                           "; names=" + gpString(f.name_list) +
                           fmt::format("; excitation={:.3f}; band={:.4f}; kpanel={}",
                                       info.excitations[info.reference_index], info.band,
                                       f.options.stiffness_panel ? 1 : 0);
  return runGnuplot(vars + f.common(), f.script("estimates"), f.log);
}

/// Fig. 2 (top right): adaption delay per step per estimator, median over seeds with the
/// spread (min .. max over the converged seeds) as error bars.
std::string plotDelays(const FigureContext& f, const RunInfo& /*info*/, const json& summary) {
  std::ostringstream out;
  out << "step";
  for (const auto& n : f.names) out << " \"" << n << "\" \"" << n << " min\" \"" << n << " max\"";
  out << " \"information delay\" \"information delay, tyre unknown\"\n";
  const json& first = summary.at("estimators").begin().value();
  // Which information columns have a value at all (an empty one is not plotted: gnuplot
  // would warn about a curve without a point).
  bool info = false, info_tyre = false;
  for (std::size_t j = 0; j < first.at("steps").size(); ++j) {
    const json& st = first.at("steps")[j];
    out << fmt::format("\"{:g}s:{:.1f}→{:.1f}\"", st.at("t").get<double>(),
                       st.at("lambda_before").get<double>(), st.at("lambda_after").get<double>());
    for (const auto& [name, e] : summary.at("estimators").items()) {
      const json& d = e.at("steps")[j].at("delay_s");
      // Summaries written before the spread have no min: the median stands for it.
      out << " " << num(d.at("median")) << " "
          << num(d.contains("min") ? d.at("min") : d.at("median")) << " " << num(d.at("max"));
    }
    // The information delay (median over seeds; "?" = none), drawn as a marker.
    const json known = st.contains("info_delay_s") ? st.at("info_delay_s").at("median") : json();
    const json unknown = st.contains("info_delay_unknown_tyre_s")
                             ? st.at("info_delay_unknown_tyre_s").at("median")
                             : json();
    info = info || !known.is_null();
    info_tyre = info_tyre || !unknown.is_null();
    out << " " << num(known) << " " << num(unknown) << "\n";
  }
  writeText(f.data / "delays.dat", out.str());
  const std::string vars = "datafile=" + gpString((f.data / "delays.dat").string()) +
                           "; outfile=" + gpString((f.fig / ("delays." + f.ext)).string()) +
                           fmt::format("; nest={}; info={}; info_tyre={}", f.names.size(),
                                       info ? 1 : 0, info_tyre ? 1 : 0);
  return runGnuplot(vars + f.common(), f.script("delays"), f.log);
}

/// Safety: over-estimation time after each downward step (median over seeds); no figure
/// without a downward step.
std::string plotOverestimation(const FigureContext& f, const RunInfo& info, const json& summary) {
  std::ostringstream out;
  out << "step";
  for (const auto& n : f.names) out << " \"" << n << "\"";
  out << "\n";
  const json& first = summary.at("estimators").begin().value();
  int rows = 0;
  for (std::size_t j = 0; j < first.at("steps").size(); ++j) {
    const json& st = first.at("steps")[j];
    if (!(st.at("lambda_after").get<double>() < st.at("lambda_before").get<double>())) continue;
    ++rows;
    out << fmt::format("\"{:g}s:{:.1f}→{:.1f}\"", st.at("t").get<double>(),
                       st.at("lambda_before").get<double>(), st.at("lambda_after").get<double>());
    for (const auto& [name, e] : summary.at("estimators").items()) {
      out << " " << num(e.at("steps")[j].at("overestimate_s").at("median"));
    }
    out << "\n";
  }
  if (rows == 0) return "";
  writeText(f.data / "overestimation.dat", out.str());
  const std::string vars = "datafile=" + gpString((f.data / "overestimation.dat").string()) +
                           "; outfile=" + gpString((f.fig / ("overestimation." + f.ext)).string()) +
                           fmt::format("; nest={}; band={:.4f}", f.names.size(), info.band);
  return runGnuplot(vars + f.common(), f.script("overestimation"), f.log);
}

/// Converged fraction against excitation, with the information bound.
std::string plotSweep(const FigureContext& f, const RunInfo& info, const json& summary) {
  std::ostringstream out;
  out << "excitation";
  for (const auto& n : f.names) out << " \"" << n << "\"";
  out << " \"information\" \"information, tyre unknown\"\n";
  const json& first = summary.at("estimators").begin().value();
  const json info_block = summary.contains("information") ? summary.at("information") : json();
  const auto sweep_field = [&](std::size_t x, const char* key) {
    return info_block.is_object() && x < info_block.at("sweep").size() &&
                   info_block.at("sweep")[x].contains(key)
               ? info_block.at("sweep")[x].at(key)
               : json();
  };
  for (std::size_t x = 0; x < first.at("sweep").size(); ++x) {
    out << num(first.at("sweep")[x].at("excitation"));
    for (const auto& [name, e] : summary.at("estimators").items()) {
      out << " " << num(e.at("sweep")[x].at("converged_fraction"));
    }
    // Fraction of the steps with an information delay.
    out << " " << num(sweep_field(x, "info_delay_fraction"));
    out << " " << num(sweep_field(x, "info_delay_unknown_tyre_fraction"));
    out << "\n";
  }
  writeText(f.data / "sweep.dat", out.str());
  const json threshold = info_block.is_object() ? info_block.at("information_threshold") : json();
  const json threshold_tyre =
      info_block.is_object() && info_block.contains("information_threshold_unknown_tyre")
          ? info_block.at("information_threshold_unknown_tyre")
          : json();
  const std::string vars =
      "datafile=" + gpString((f.data / "sweep.dat").string()) +
      "; outfile=" + gpString((f.fig / ("sweep." + f.ext)).string()) +
      fmt::format("; nest={}; required={:.4f}; info_threshold={:.4f}; info_threshold_tyre={:.4f}",
                  f.names.size(), info.required_fraction,
                  threshold.is_number() ? threshold.get<double>() : -1.0,
                  threshold_tyre.is_number() ? threshold_tyre.get<double>() : -1.0);
  return runGnuplot(vars + f.common(), f.script("sweep"), f.log);
}

}  // namespace

std::string figureExtension(const std::string& format) {
  if (format == "png" || format == "svg" || format == "pdf") return format;
  throw InputError("command line", 0, "--figure-format",
                   "expected png, svg or pdf, got '" + format + "'");
}

std::vector<std::string> writeFigures(const std::string& dir, const RunInfo& info,
                                      const json& summary, const FigureOptions& options) {
  FigureContext f;
  f.options = options;
  f.ext = figureExtension(options.format);
  f.dir = dir;
  f.fig = fs::path(dir) / "figures";
  f.data = f.fig / "data";
  fs::create_directories(f.data);
  f.log = f.fig / "gnuplot.log";
  fs::remove(f.log);
  if (fs::absolute(dir).string().find('\'') != std::string::npos) {
    return {"output path contains a quote: no figures"};
  }
  for (const auto& [name, e] : summary.at("estimators").items()) f.names.push_back(name);
  for (const auto& n : f.names) f.name_list += (f.name_list.empty() ? "" : " ") + n;
  std::vector<std::string> warnings;
  for (auto* plot : {plotTyreCurves, plotEstimates, plotDelays, plotOverestimation, plotSweep}) {
    const std::string w = plot(f, info, summary);
    if (!w.empty()) warnings.push_back(w);
  }
  return warnings;
}

}  // namespace motomu::harness
