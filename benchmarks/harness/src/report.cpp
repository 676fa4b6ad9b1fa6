/// @file report.cpp
/// Tables and traces. Numbers in tables: delays and times with 2 decimals, fractions as
/// percentages with 0 decimals in Markdown/LaTeX and full precision in CSV; null -> "n/c"
/// (not converged / no value) in Markdown and LaTeX, empty in CSV.
#include "motomu/harness/report.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"

namespace motomu::harness {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

/// Written beside PATH and renamed when complete (core/output_file.hpp): a run killed or
/// failing while writing leaves no truncated file under the final name.
void writeText(const std::string& path, const std::string& text) {
  writeFileAtomically(path, text);
}

/// CSV cell of a number or null (full precision).
std::string csvNum(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  return fmt::format("{}", v.get<double>());  // shortest representation that round-trips
}

/// Formatted number or `none` for null.
std::string fix(const json& v, int decimals, const std::string& none = "n/c") {
  if (v.is_null()) return none;
  return fmt::format("{:.{}f}", v.get<double>(), decimals);
}

std::string percent(const json& v, const std::string& none = "n/c") {
  if (v.is_null()) return none;
  return fmt::format("{:.0f} %", 100.0 * v.get<double>());
}

std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string texEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_':
        out += "\\_";
        break;
      case '%':
        out += "\\%";
        break;
      case '&':
        out += "\\&";
        break;
      case '#':
        out += "\\#";
        break;
      case '$':
        out += "\\$";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const json& estimators(const json& s) { return s.at("estimators"); }

bool multiScenario(const json& s) { return s.at("settings").at("scenarios").size() > 1; }

/// Label of a step: "t = 20 s, 1.00 -> 0.60" (lambda_mux before/after).
std::string stepLabel(const json& st, bool with_scenario, const char* arrow) {
  std::string label = fmt::format("{:g}", st.at("t").get<double>());
  if (with_scenario) label = st.at("scenario").get<std::string>() + " " + label;
  return label + fmt::format(" | {:.2f} {} {:.2f}", st.at("lambda_before").get<double>(), arrow,
                             st.at("lambda_after").get<double>());
}

}  // namespace

void writeSummaryJson(const std::string& path, const json& summary) {
  writeText(path, summary.dump(2) + "\n");
}

json readSummaryJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open summary");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path, 0, "", std::string("malformed summary: ") + e.what());
  }
}

/// The summary's information block (docs/information.md); null for summaries written before it.
static const json& informationBlock(const json& s) {
  static const json kNull = nullptr;
  return s.contains("information") ? s.at("information") : kNull;
}
/// key of an object, null if absent (older summaries).
static const json& field(const json& j, const char* key) {
  static const json kNull = nullptr;
  return j.is_object() && j.contains(key) ? j.at(key) : kNull;
}

std::string comparisonCsv(const json& s) {
  std::ostringstream out;
  out << "estimator,type,reference_excitation,excitation_threshold,delay_median_s,delay_max_s,"
         "first_entry_median_s,converged_fraction,rmse,max_abs_error,update_us_median,"
         "update_us_p99,update_us_max,iterations_median,iterations_max,real_time_factor,"
         "failed_cases,solve_update_us_median,solve_update_us_p99,compute_s,"
         "overestimate_median_s,overestimate_mean_s,overestimate_max_s,information_threshold,"
         "delay_ratio,below_bound_fraction,information_threshold_unknown_tyre,"
         "delay_ratio_unknown_tyre\n";
  const json& info = informationBlock(s);
  for (const auto& [name, e] : estimators(s).items()) {
    out << csvText(name) << "," << csvText(e.at("type").get<std::string>()) << ","
        << csvNum(e.at("reference_excitation")) << "," << csvNum(e.at("excitation_threshold"))
        << "," << csvNum(e.at("delay_s").at("median")) << "," << csvNum(e.at("delay_s").at("max"))
        << "," << csvNum(e.at("first_entry_s").at("median")) << ","
        << csvNum(e.at("converged_fraction")) << "," << csvNum(e.at("rmse")) << ","
        << csvNum(e.at("max_abs_error")) << "," << csvNum(e.at("update_us").at("median")) << ","
        << csvNum(e.at("update_us").at("p99")) << "," << csvNum(e.at("update_us").at("max")) << ","
        << csvNum(e.at("iterations").at("median")) << "," << csvNum(e.at("iterations").at("max"))
        << "," << csvNum(e.at("real_time_factor")) << "," << e.at("failed_cases").size() << ","
        << csvNum(e.at("solve_update_us").at("median")) << ","
        << csvNum(e.at("solve_update_us").at("p99")) << "," << csvNum(e.at("compute_s")) << ","
        << csvNum(e.at("overestimate_s").at("median")) << ","
        << csvNum(e.at("overestimate_s").at("mean")) << ","
        << csvNum(e.at("overestimate_s").at("max")) << ","
        << csvNum(field(info, "information_threshold")) << ","
        << csvNum(field(field(e, "information"), "delay_ratio")) << ","
        << csvNum(field(field(e, "information"), "below_bound_fraction")) << ","
        << csvNum(field(info, "information_threshold_unknown_tyre")) << ","
        << csvNum(field(field(e, "information"), "delay_ratio_unknown_tyre")) << "\n";
  }
  return out.str();
}

std::string stepsCsv(const json& s) {
  std::ostringstream out;
  out << "estimator,scenario,step,t,lambda_before,lambda_after,mu_before,mu_after,runs,"
         "converged_fraction,delay_median_s,delay_max_s,first_entry_median_s,"
         "first_entry_max_s,overestimate_median_s,overestimate_max_s,info_delay_median_s,"
         "info_delay_max_s,info_delay_unknown_tyre_median_s,info_delay_unknown_tyre_max_s\n";
  for (const auto& [name, e] : estimators(s).items()) {
    for (const char* key : {"initial", "steps"}) {
      for (const auto& st : e.at(key)) {
        out << csvText(name) << "," << csvText(st.at("scenario").get<std::string>()) << ","
            << st.at("index").get<int>() << "," << csvNum(st.at("t")) << ","
            << csvNum(st.at("lambda_before")) << "," << csvNum(st.at("lambda_after")) << ","
            << csvNum(st.at("mu_before")) << "," << csvNum(st.at("mu_after")) << ","
            << st.at("runs").get<int>() << "," << csvNum(st.at("converged_fraction")) << ","
            << csvNum(st.at("delay_s").at("median")) << "," << csvNum(st.at("delay_s").at("max"))
            << "," << csvNum(st.at("first_entry_s").at("median")) << ","
            << csvNum(st.at("first_entry_s").at("max")) << ","
            << csvNum(st.at("overestimate_s").at("median")) << ","
            << csvNum(st.at("overestimate_s").at("max")) << ","
            << csvNum(field(field(st, "info_delay_s"), "median")) << ","
            << csvNum(field(field(st, "info_delay_s"), "max")) << ","
            << csvNum(field(field(st, "info_delay_unknown_tyre_s"), "median")) << ","
            << csvNum(field(field(st, "info_delay_unknown_tyre_s"), "max")) << "\n";
      }
    }
  }
  return out.str();
}

std::string sweepCsv(const json& s) {
  std::ostringstream out;
  out << "estimator,excitation,steps,converged,converged_fraction,delay_median_s,"
         "first_entry_median_s,achieved_excitation_median,overestimate_median_s,"
         "overestimate_max_s,info_delay_steps,info_delay_median_s,info_delay_unknown_tyre_steps,"
         "info_delay_unknown_tyre_median_s\n";
  for (const auto& [name, e] : estimators(s).items()) {
    for (const auto& p : e.at("sweep")) {
      out << csvText(name) << "," << csvNum(p.at("excitation")) << "," << p.at("steps").get<long>()
          << "," << p.at("converged").get<long>() << "," << csvNum(p.at("converged_fraction"))
          << "," << csvNum(p.at("delay_median_s")) << "," << csvNum(p.at("first_entry_median_s"))
          << "," << csvNum(p.at("achieved_excitation_median")) << ","
          << csvNum(p.at("overestimate_median_s")) << "," << csvNum(p.at("overestimate_max_s"))
          << "," << csvNum(field(p, "info_delay_steps")) << ","
          << csvNum(field(p, "info_delay_median_s")) << ","
          << csvNum(field(p, "info_delay_unknown_tyre_steps")) << ","
          << csvNum(field(p, "info_delay_unknown_tyre_median_s")) << "\n";
    }
  }
  return out.str();
}

std::string comparisonMarkdown(const json& s) {
  std::ostringstream out;
  const json& set = s.at("settings");
  const int seeds = set.at("seeds").get<int>();
  out << fmt::format(
      "Suite `{}`: {} seeds, reference excitation {:.2f}, band ±{:.0f} %, {} of {} cases "
      "failed.\n\n",
      s.at("suite").get<std::string>(), seeds, set.at("reference_excitation").get<double>(),
      100.0 * set.at("band").get<double>(), s.at("cases").at("failed").get<int>(),
      s.at("cases").at("total").get<int>());
  out << "| estimator | type | excitation threshold | delay median [s] | delay max [s] | "
         "converged | over-estimation median / max [s] | RMSE | update median [µs] | "
         "update p99 [µs] | failed | delay / information delay | below bound | "
         "delay / information delay, tyre unknown |\n";
  out << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [name, e] : estimators(s).items()) {
    const bool offline = e.contains("real_time") && !e.at("real_time").get<bool>();
    out << "| " << name << " | " << e.at("type").get<std::string>() << (offline ? " (offline)" : "")
        << " | " << fix(e.at("excitation_threshold"), 2, "none") << " | "
        << fix(e.at("delay_s").at("median"), 2) << " | " << fix(e.at("delay_s").at("max"), 2)
        << " | " << percent(e.at("converged_fraction")) << " | "
        << fix(e.at("overestimate_s").at("median"), 2, "-") << " / "
        << fix(e.at("overestimate_s").at("max"), 2, "-") << " | " << fix(e.at("rmse"), 3, "-")
        << " | " << fix(e.at("update_us").at("median"), 1, "-") << " | "
        << fix(e.at("update_us").at("p99"), 1, "-") << " | " << e.at("failed_cases").size() << " | "
        << fix(field(field(e, "information"), "delay_ratio"), 1, "-") << " | "
        << percent(field(field(e, "information"), "below_bound_fraction")) << " | "
        << fix(field(field(e, "information"), "delay_ratio_unknown_tyre"), 1, "-") << " |\n";
  }
  const json& info = informationBlock(s);
  if (!info.is_null()) {
    out << "\nInformation limit (docs/information.md): information threshold "
        << fix(info.at("information_threshold"), 2, "none")
        << ", information delay at the reference excitation median "
        << fix(info.at("info_delay_s").at("median"), 3, "none") << " s (max "
        << fix(info.at("info_delay_s").at("max"), 3, "none")
        << " s). Delay / information delay: median delay over median information delay at the "
           "reference excitation; below bound: converged steps (all excitations) whose delay is "
           "below the information delay by more than the trace resolution, or that have none.\n";
    if (info.contains("information_threshold_unknown_tyre")) {
      out << "\nWith the tyre unknown (slip stiffness scales k_1, k_2 unknown constants, prior std "
          << fix(field(info, "unknown_tyre_prior_sigma_k"), 2, "?")
          << ", learnt from the whole run): information threshold "
          << fix(info.at("information_threshold_unknown_tyre"), 2, "none")
          << ", information delay at the reference excitation median "
          << fix(info.at("info_delay_unknown_tyre_s").at("median"), 3, "none") << " s (max "
          << fix(info.at("info_delay_unknown_tyre_s").at("max"), 3, "none") << " s).\n";
    }
  }
  // Cost.
  out << "\nCost at the reference excitation: wall time per update; solver updates are those "
         "reporting iterations > 0.\n\n";
  out << "| estimator | update median [µs] | update p99 [µs] | update max [µs] | "
         "solver update median [µs] | solver update p99 [µs] | iterations median / max | "
         "real-time factor | compute, all cases [s] |\n";
  out << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [name, e] : estimators(s).items()) {
    const json& u = e.at("update_us");
    const json& v = e.at("solve_update_us");
    const json& it = e.at("iterations");
    out << "| " << name << " | " << fix(u.at("median"), 1, "-") << " | " << fix(u.at("p99"), 1, "-")
        << " | " << fix(u.at("max"), 0, "-") << " | " << fix(v.at("median"), 1, "-") << " | "
        << fix(v.at("p99"), 1, "-") << " | "
        << (it.at("median").is_null() ? std::string("-")
                                      : std::to_string(it.at("median").get<int>()) + " / " +
                                            std::to_string(it.at("max").get<int>()))
        << " | " << fix(e.at("real_time_factor"), 1, "-") << " | " << fix(e.at("compute_s"), 1, "-")
        << " |\n";
  }
  // Per-step delay table (the paper's bar chart).
  const bool multi = multiScenario(s);
  out << "\nAdaption delay per friction step at the reference excitation: median (max) over "
         "converged seeds [s], converged fraction.\n\n";
  out << "| step | t [s] | λμx |";
  for (const auto& [name, e] : estimators(s).items()) out << " " << name << " |";
  out << " information | information, tyre unknown |";
  out << "\n|---:|---|---|";
  for (std::size_t i = 0; i < estimators(s).size(); ++i) out << "---:|";
  out << "---:|---:|";
  out << "\n";
  const json& first = estimators(s).begin().value();
  for (std::size_t j = 0; j < first.at("steps").size(); ++j) {
    const json& st = first.at("steps")[j];
    std::string label = stepLabel(st, multi, "→");
    out << "| " << st.at("index").get<int>() << " | " << label << " |";
    for (const auto& [name, e] : estimators(s).items()) {
      const json& x = e.at("steps")[j];
      out << " " << fix(x.at("delay_s").at("median"), 2) << " ("
          << fix(x.at("delay_s").at("max"), 2) << "), " << percent(x.at("converged_fraction"))
          << " |";
    }
    {
      const json& d = field(st, "info_delay_s");
      const json& r = field(st, "info_delay_runs");
      out << " " << fix(field(d, "median"), 3, "none") << " (" << fix(field(d, "max"), 3, "none")
          << "), " << (r.is_null() ? std::string("-") : std::to_string(r.get<int>())) << "/"
          << st.at("runs").get<int>() << " |";
      const json& du = field(st, "info_delay_unknown_tyre_s");
      const json& ru = field(st, "info_delay_unknown_tyre_runs");
      out << " " << fix(field(du, "median"), 3, "none") << " (" << fix(field(du, "max"), 3, "none")
          << "), " << (ru.is_null() ? std::string("-") : std::to_string(ru.get<int>())) << "/"
          << st.at("runs").get<int>() << " |";
    }
    out << "\n";
  }
  // Sweep table.
  out << "\nExcitation sweep: converged fraction of all steps over all seeds (median delay "
         "[s]); information: fraction of the steps with an information delay (its median "
         "[s]), with the tyre known and unknown.\n\n| excitation |";
  for (const auto& [name, e] : estimators(s).items()) out << " " << name << " |";
  out << " information | information, tyre unknown |";
  out << "\n|---:|";
  for (std::size_t i = 0; i < estimators(s).size(); ++i) out << "---:|";
  out << "---:|---:|";
  out << "\n";
  for (std::size_t x = 0; x < first.at("sweep").size(); ++x) {
    out << "| " << fix(first.at("sweep")[x].at("excitation"), 2) << " |";
    for (const auto& [name, e] : estimators(s).items()) {
      const json& p = e.at("sweep")[x];
      out << " " << percent(p.at("converged_fraction")) << " (" << fix(p.at("delay_median_s"), 2)
          << ") |";
    }
    {
      const json& sw = field(info, "sweep");
      const json& p = sw.is_array() && x < sw.size() ? sw[x] : json(nullptr);
      out << " " << percent(field(p, "info_delay_fraction")) << " ("
          << fix(field(p, "info_delay_median_s"), 3) << ") |";
      out << " " << percent(field(p, "info_delay_unknown_tyre_fraction")) << " ("
          << fix(field(p, "info_delay_unknown_tyre_median_s"), 3) << ") |";
    }
    out << "\n";
  }
  // Safety: over-estimation time after each downward step, and along the sweep.
  out << "\nOver-estimation time after each downward step at the reference excitation (time with "
         "μ̂ > (1 + band) μ_max): median (max) over seeds [s].\n\n";
  out << "| step | t [s] | λμx |";
  for (const auto& [name, e] : estimators(s).items()) out << " " << name << " |";
  out << "\n|---:|---|---|";
  for (std::size_t i = 0; i < estimators(s).size(); ++i) out << "---:|";
  out << "\n";
  for (std::size_t j = 0; j < first.at("steps").size(); ++j) {
    const json& st = first.at("steps")[j];
    if (!(st.at("lambda_after").get<double>() < st.at("lambda_before").get<double>())) continue;
    out << "| " << st.at("index").get<int>() << " | " << stepLabel(st, multi, "→") << " |";
    for (const auto& [name, e] : estimators(s).items()) {
      const json& x = e.at("steps")[j].at("overestimate_s");
      out << " " << fix(x.at("median"), 2, "-") << " (" << fix(x.at("max"), 2, "-") << ") |";
    }
    out << "\n";
  }
  out << "\nOver-estimation time after downward steps per excitation: median (max) over all "
         "downward steps and seeds [s].\n\n| excitation |";
  for (const auto& [name, e] : estimators(s).items()) out << " " << name << " |";
  out << "\n|---:|";
  for (std::size_t i = 0; i < estimators(s).size(); ++i) out << "---:|";
  out << "\n";
  for (std::size_t x = 0; x < first.at("sweep").size(); ++x) {
    out << "| " << fix(first.at("sweep")[x].at("excitation"), 2) << " |";
    for (const auto& [name, e] : estimators(s).items()) {
      const json& p = e.at("sweep")[x];
      out << " " << fix(p.at("overestimate_median_s"), 2, "-") << " ("
          << fix(p.at("overestimate_max_s"), 2, "-") << ") |";
    }
    out << "\n";
  }
  return out.str();
}

std::string comparisonLatex(const json& s) {
  std::ostringstream out;
  out << "% Generated by motomu run (suite " << texEscape(s.at("suite").get<std::string>())
      << "). Requires \\usepackage{booktabs}.\n";
  out << "\\begin{tabular}{llrrrrrrrrr}\n\\toprule\n";
  out << "Estimator & Type & Threshold & \\multicolumn{2}{c}{Delay [s]} & Converged & "
         "\\multicolumn{2}{c}{Over-estimation [s]} & RMSE & "
         "\\multicolumn{2}{c}{Update [$\\mu$s]} \\\\\n";
  out << "\\cmidrule(lr){4-5}\\cmidrule(lr){7-8}\\cmidrule(lr){10-11}\n";
  out << " & & & median & max & & median & max & & median & p99 \\\\\n\\midrule\n";
  for (const auto& [name, e] : estimators(s).items()) {
    out << texEscape(name) << " & " << texEscape(e.at("type").get<std::string>()) << " & "
        << fix(e.at("excitation_threshold"), 2, "--") << " & "
        << fix(e.at("delay_s").at("median"), 2, "--") << " & "
        << fix(e.at("delay_s").at("max"), 2, "--") << " & "
        << texEscape(percent(e.at("converged_fraction"), "--")) << " & "
        << fix(e.at("overestimate_s").at("median"), 2, "--") << " & "
        << fix(e.at("overestimate_s").at("max"), 2, "--") << " & " << fix(e.at("rmse"), 3, "--")
        << " & " << fix(e.at("update_us").at("median"), 1, "--") << " & "
        << fix(e.at("update_us").at("p99"), 1, "--") << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\n";
  // Per-step delays.
  const std::size_t m = estimators(s).size();
  const bool multi = multiScenario(s);
  out << "\\begin{tabular}{" << (multi ? "l" : "") << "rrc" << std::string(m + 2, 'r')
      << "}\n\\toprule\n";
  out << (multi ? "Scenario & " : "") << "Step & $t$ [s] & $\\lambda_{\\mu x}$";
  for (const auto& [name, e] : estimators(s).items()) out << " & " << texEscape(name);
  out << " & Information & Inf., tyre unknown";
  out << " \\\\\n\\midrule\n";
  const json& first = estimators(s).begin().value();
  for (std::size_t j = 0; j < first.at("steps").size(); ++j) {
    const json& st = first.at("steps")[j];
    if (multi) out << texEscape(st.at("scenario").get<std::string>()) << " & ";
    out << st.at("index").get<int>() << " & " << fmt::format("{:g}", st.at("t").get<double>())
        << " & "
        << fmt::format("${:.2f} \\to {:.2f}$", st.at("lambda_before").get<double>(),
                       st.at("lambda_after").get<double>());
    for (const auto& [name, e] : estimators(s).items()) {
      const json& x = e.at("steps")[j];
      out << " & " << fix(x.at("delay_s").at("median"), 2, "--") << " ("
          << fix(x.at("delay_s").at("max"), 2, "--") << ")";
    }
    const json& id = field(st, "info_delay_s");
    out << " & " << fix(field(id, "median"), 3, "--") << " (" << fix(field(id, "max"), 3, "--")
        << ")";
    const json& iu = field(st, "info_delay_unknown_tyre_s");
    out << " & " << fix(field(iu, "median"), 3, "--") << " (" << fix(field(iu, "max"), 3, "--")
        << ")";
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n";
  const json& info = informationBlock(s);
  if (!info.is_null()) {
    out << "% Information threshold: " << fix(info.at("information_threshold"), 2, "none")
        << ", with the tyre unknown "
        << fix(field(info, "information_threshold_unknown_tyre"), 2, "none")
        << " (docs/information.md)\n";
  }
  return out.str();
}

std::string traceCsv(const std::vector<TraceRow>& trace) {
  std::ostringstream out;
  // k1..k2_sigma: the estimated slip stiffness scales (empty when not estimated); lkx1, lkx2:
  // the plant tyres' LKX (the truth of k for .tir files with LKX = 1).
  out << "t,mu_max,mu_hat,mu_sigma,mu1,mu2,T1,T2,lambda_mux,excitation,k1,k2,k1_sigma,k2_sigma,"
         "lkx1,lkx2\n";
  const auto opt = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); };
  for (const auto& r : trace) {
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.t, r.mu_true,
                       r.mu_hat, r.mu_sigma, r.mu1, r.mu2, r.T1, r.T2, r.lambda_mux, r.excitation,
                       opt(r.k1), opt(r.k2), opt(r.k1_sigma), opt(r.k2_sigma), opt(r.lkx1),
                       opt(r.lkx2));
  }
  return out.str();
}

void writeTraceCsv(const std::string& path, const std::vector<TraceRow>& trace) {
  writeText(path, traceCsv(trace));
}

std::vector<std::string> writeReport(const std::string& dir, const RunInfo& info,
                                     const std::vector<CaseResult>& results, const json& summary,
                                     bool figures, const std::string& figure_format) {
  fs::create_directories(dir);
  fs::create_directories(fs::path(dir) / "traces");
  // The traces first, in a commit step of their own: the figures read them. Then one commit
  // step for the report: every file is written to its temporary first; only when all of them
  // were written are they renamed, summary.json last (its presence means the whole report is
  // there). A failed write leaves no comparison.* without summary.json.
  OutputSet traces;
  const std::vector<CaseSpec> cases = enumerateCases(info);
  for (const auto& r : results) {
    if (r.id < 0 || r.id >= static_cast<int>(cases.size()) || !cases[r.id].trace) continue;
    traces.addText((fs::path(dir) / "traces" / (r.estimator + ".csv")).string(), traceCsv(r.trace));
  }
  traces.commit();
  OutputSet report;
  report.addText((fs::path(dir) / "comparison.csv").string(), comparisonCsv(summary));
  report.addText((fs::path(dir) / "comparison_steps.csv").string(), stepsCsv(summary));
  report.addText((fs::path(dir) / "comparison_sweep.csv").string(), sweepCsv(summary));
  report.addText((fs::path(dir) / "comparison.md").string(), comparisonMarkdown(summary));
  report.addText((fs::path(dir) / "comparison.tex").string(), comparisonLatex(summary));
  std::vector<std::string> warnings;
  if (figures) {
    FigureOptions options;
    options.format = figure_format;
    options.stiffness_panel = false;
    for (const auto& r : results) {
      for (const TraceRow& row : r.trace) {
        if (std::isfinite(row.k1)) {
          options.stiffness_panel = true;
          break;
        }
      }
    }
    warnings = writeFigures(dir, info, summary, options);
  }
  report.addText((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n");
  report.commit();
  return warnings;
}

OutputDirectoryLock::OutputDirectoryLock(const std::string& dir, DirectoryLock mode) {
  const std::string path = (fs::path(dir) / "cases" / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(dir, 0, "--out",
                     "cannot create the lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd_, (mode == DirectoryLock::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir, 0, "--out",
                     err == EWOULDBLOCK
                         ? std::string("another motomu run or merge is writing into this "
                                       "directory (") +
                               path + " is locked): expected another --out, or wait until it ends"
                         : "cannot lock " + path + ": " + std::strerror(err));
  }
}
OutputDirectoryLock::~OutputDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}
OutputDirectoryLock::OutputDirectoryLock(OutputDirectoryLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}
OutputDirectoryLock& OutputDirectoryLock::operator=(OutputDirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

OutputDirectoryLock prepareOutputDirectory(const std::string& dir, StaleShards shards,
                                           DirectoryLock lock_mode) {
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) {
    throw InputError(dir, 0, "--out", "exists and is not a directory");
  }
  const bool existed = fs::exists(d, ec);
  if (existed && !fs::is_empty(d, ec) && !fs::is_directory(d / "cases", ec)) {
    throw InputError(dir, 0, "--out",
                     "is not empty and holds no motomu run (no cases/): expected a new or empty "
                     "directory, or the directory of an earlier run");
  }
  try {
    fs::create_directories(d / "cases");
  } catch (const fs::filesystem_error& e) {
    throw InputError(dir, 0, "--out", std::string("cannot create the directory: ") + e.what());
  }
  {
    // A temporary created and removed: the directory takes files (the reason if not).
    OutputFile probe((d / ".motomu-write-check").string(), "--out");
  }
  OutputDirectoryLock lock(dir, lock_mode);  // before anything of an earlier run is removed
  // The report of an earlier run would sit beside this run's shards and look complete.
  for (const char* name : {"summary.json", "comparison.csv", "comparison_steps.csv",
                           "comparison_sweep.csv", "comparison.md", "comparison.tex"}) {
    fs::remove(d / name, ec);
  }
  fs::remove_all(d / "figures", ec);
  if (fs::is_directory(d / "traces", ec)) {
    for (const auto& e : fs::directory_iterator(d / "traces", ec)) {
      if (e.path().extension() == ".csv") fs::remove(e.path(), ec);
    }
  }
  if (shards == StaleShards::kRemoveAll) {
    for (const auto& e : fs::directory_iterator(d / "cases", ec)) {
      if (e.path().extension() == ".jsonl") fs::remove(e.path(), ec);
    }
  }
  return lock;
}

}  // namespace motomu::harness
