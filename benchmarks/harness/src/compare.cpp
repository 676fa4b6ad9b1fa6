/// @file compare.cpp
/// Several estimators over one log: the replays in worker processes (runTasks), the metrics
/// with computeRunMetrics, the CSV and Markdown tables and the figure.
#include "motomu/harness/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "motomu/core/data_dir.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/statistics.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/runner.hpp"

namespace motomu::harness {

namespace {

/// The status words in the order of the tables.
const char* const kStatusWords[] = {"ok", "gated", "hold", "missing", "failed", "timeout"};

/// %.17g, or an empty field for none.
std::string field(const std::optional<double>& v) {
  return v ? fmt::format("{:.17g}", *v) : std::string();
}

/// A short number for the Markdown tables ("–" for none).
std::string shortNumber(const std::optional<double>& v, const char* format = "{:.3f}") {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("–");
}

}  // namespace

std::string compareColumnName(const std::string& name) {
  std::string out = name;
  for (char& ch : out) {
    const bool keep = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                      (ch >= '0' && ch <= '9') || ch == '_' || ch == '.' || ch == '+' || ch == '-';
    if (!keep) ch = '_';
  }
  return out;
}

Comparison compareEstimators(const MeasurementLog& log, std::vector<LoadedEstimator>& estimators,
                             int jobs, const MetricOptions& metric_options,
                             const CancelFunction& cancelled) {
  metric_options.validate();
  Comparison c;
  c.metric_options = metric_options;
  const std::size_t n = log.samples.size();
  c.t.resize(n);
  c.T1.resize(n);
  c.T2.resize(n);
  c.ax.resize(n);
  c.utilisation.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = log.samples[i];
    c.t[i] = s.t;
    c.T1[i] = s.T1;
    c.T2[i] = s.T2;
    c.ax[i] = s.ax;
    c.utilisation[i] = std::abs(s.ax) / kStandardGravity;
  }
  if (log.hasTruth()) {
    c.mu_true.resize(n);
    for (std::size_t i = 0; i < n; ++i) c.mu_true[i] = log.truth[i].mu_max;
    c.step_times = stepTimesFromTruth(c.t, c.mu_true);
  }
  if (!log.conditions.empty()) {
    c.wet_class.assign(n, -1);
    std::size_t next = 0;
    int current = -1;
    for (std::size_t i = 0; i < n; ++i) {
      for (; next < log.conditions.size() && log.conditions[next].row == i; ++next) {
        current = log.conditions[next].wet_class;
      }
      c.wet_class[i] = current;
    }
  }

  // Distinct column names: the tables and the CSV are keyed by them.
  std::map<std::string, const LoadedEstimator*> columns;
  for (const LoadedEstimator& e : estimators) {
    const std::string column = compareColumnName(e.name);
    auto [it, inserted] = columns.emplace(column, &e);
    if (!inserted) {
      throw InputError(e.config_path, e.name_line, "name",
                       "another estimator of the comparison has the column name '" + column +
                           "' (" + it->second->config_path +
                           "): expected a different `name:` in one of the configs");
    }
  }

  // One case and one task per estimator; the heaviest first (runTasks sorts by cost).
  std::vector<CaseSpec> cases(estimators.size());
  std::vector<Task> tasks(estimators.size());
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    cases[i].id = static_cast<int>(i);
    cases[i].estimator = static_cast<int>(i);
    tasks[i].case_ids = {static_cast<int>(i)};
    tasks[i].cost = estimators[i].traits.relative_cost;
  }
  // In process the replay asks `cancelled` itself (a worker never calls the caller's function).
  const CancelFunction in_process = jobs <= 0 ? cancelled : CancelFunction();
  const TaskFunction replay = [&](const std::vector<CaseSpec>& specs) {
    std::vector<CaseResult> out;
    for (const CaseSpec& spec : specs) {
      auto last_check = std::chrono::steady_clock::now();
      CaseResult r;
      r.id = spec.id;
      r.estimator = estimators[spec.estimator].name;
      r.trace.resize(n);
      try {
        replayLog(*estimators[spec.estimator].estimator, log,
                  [&](std::size_t row, const Estimate& e) {
                    if (in_process && row % 256 == 255) {
                      const auto now = std::chrono::steady_clock::now();
                      if (now - last_check >= std::chrono::milliseconds(kCancelPollMs)) {
                        last_check = now;
                        if (in_process()) throw RunCancelled();
                      }
                    }
                    TraceRow& x = r.trace[row];
                    x.t = e.t;
                    x.mu_hat = e.mu_max;
                    x.mu_sigma = e.mu_sigma;
                    r.update_us.add(e.update_us);
                    r.compute_s += e.update_us * 1e-6;
                    ++r.statuses[toString(e.status)];
                  });
        r.ok = true;
      } catch (const RunCancelled&) {
        throw;  // the comparison stops; not a failed estimator
      } catch (const std::exception& e) {
        r.ok = false;
        r.message = e.what();
        r.trace.clear();
      }
      out.push_back(std::move(r));
    }
    return out;
  };
  const std::vector<CaseResult> results = runTasks(cases, tasks, replay, jobs, {}, cancelled);

  for (std::size_t i = 0; i < estimators.size(); ++i) {
    const CaseResult& r = results[i];
    const LoadedEstimator& e = estimators[i];
    if (!r.ok || r.trace.size() != n) {
      throw std::runtime_error(
          "estimator '" + e.name + "' (" + e.config_path +
          ") failed on the log: " + (r.message.empty() ? std::string("no estimates") : r.message));
    }
    ComparedEstimator out;
    out.name = e.name;
    out.column = compareColumnName(e.name);
    out.type = e.estimator->name();
    out.config_path = e.config_path;
    out.real_time = e.traits.real_time;
    out.mu_hat.resize(n);
    out.mu_sigma.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      out.mu_hat[j] = r.trace[j].mu_hat;
      out.mu_sigma[j] = r.trace[j].mu_sigma;
    }
    out.statuses = r.statuses;
    out.update_us = r.update_us;
    if (c.hasTruth()) {
      out.metrics = computeRunMetrics(c.t, c.mu_true, out.mu_hat, c.step_times, metric_options);
    }
    c.estimators.push_back(std::move(out));
  }
  return c;
}

std::string comparisonSamplesCsv(const Comparison& c) {
  std::string out = "t,T1,T2,ax,utilisation";
  if (!c.wet_class.empty()) out += ",wet_class";
  if (c.hasTruth()) out += ",mu_max";
  for (const ComparedEstimator& e : c.estimators) {
    out += ",mu_hat_" + e.column + ",mu_sigma_" + e.column;
  }
  out += "\n";
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    out += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", c.t[i], c.T1[i], c.T2[i], c.ax[i],
                       c.utilisation[i]);
    if (!c.wet_class.empty()) out += fmt::format(",{}", c.wet_class[i]);
    if (c.hasTruth()) out += fmt::format(",{:.17g}", c.mu_true[i]);
    for (const ComparedEstimator& e : c.estimators) {
      out += fmt::format(",{:.17g},{:.17g}", e.mu_hat[i], e.mu_sigma[i]);
    }
    out += "\n";
  }
  return out;
}

std::string comparisonWindowsCsv(const Comparison& c) {
  std::string out =
      "estimator,window,t_start,mu_before,mu_after,converged,delay_s,first_entry_s,"
      "overestimate_s,samples\n";
  for (const ComparedEstimator& e : c.estimators) {
    if (!e.metrics) continue;
    for (const WindowMetrics& w : e.metrics->windows) {
      out += fmt::format("{},{},{:.17g},{:.17g},{:.17g},{},{},{},{:.17g},{}\n", e.column, w.index,
                         w.t_start, w.mu_before, w.mu_after, w.converged ? 1 : 0, field(w.delay_s),
                         field(w.first_entry_s), w.overestimate_s, w.samples);
    }
  }
  return out;
}

namespace {

/// The step windows' delays (converged steps only) and the summed over-estimation time.
struct StepSummary {
  std::vector<double> delays;
  double overestimate_s = 0.0;
};

StepSummary stepSummary(const RunMetrics& m) {
  StepSummary s;
  for (const WindowMetrics& w : m.windows) {
    if (w.index == 0) continue;
    if (w.delay_s) s.delays.push_back(*w.delay_s);
    s.overestimate_s += w.overestimate_s;
  }
  return s;
}

long statusCount(const ComparedEstimator& e, const char* word) {
  const auto it = e.statuses.find(word);
  return it == e.statuses.end() ? 0 : it->second;
}

std::optional<double> quantile(const LogHistogram& h, double q) {
  if (h.count() == 0) return std::nullopt;
  return h.quantile(q);
}

std::optional<double> mean(const LogHistogram& h) {
  if (h.count() == 0) return std::nullopt;
  return h.sum() / static_cast<double>(h.count());
}

}  // namespace

std::string comparisonSummaryCsv(const Comparison& c) {
  std::string out =
      "estimator,type,steps,converged_steps,median_delay_s,max_delay_s,overestimate_s,rmse,"
      "max_abs_error,update_us_mean,update_us_p99";
  for (const char* w : kStatusWords) out += std::string(",") + w;
  out += "\n";
  for (const ComparedEstimator& e : c.estimators) {
    out += e.column + "," + e.type;
    if (e.metrics) {
      const StepSummary s = stepSummary(*e.metrics);
      out += fmt::format(",{},{},{},{},{:.17g},{},{}", e.metrics->steps, e.metrics->converged_steps,
                         field(median(s.delays)), field(maxOf(s.delays)), s.overestimate_s,
                         field(e.metrics->rmse), field(e.metrics->max_abs_error));
    } else {
      out += ",,,,,,,";
    }
    out += fmt::format(",{},{}", field(mean(e.update_us)), field(quantile(e.update_us, 0.99)));
    for (const char* w : kStatusWords) out += fmt::format(",{}", statusCount(e, w));
    out += "\n";
  }
  return out;
}

std::string comparisonMarkdown(const Comparison& c, const std::string& log_name) {
  std::string out = "# Estimators on " + log_name + "\n\n";
  out += fmt::format("{} samples, t = {:g} .. {:g} s", c.t.size(), c.t.empty() ? 0.0 : c.t.front(),
                     c.t.empty() ? 0.0 : c.t.back());
  if (c.hasTruth()) {
    const std::vector<bool> scored = scoredWindows(c.step_times, c.t.front(), c.t.back());
    const auto n_scored = std::count(scored.begin() + 1, scored.end(), true);
    out += fmt::format("; truth mu_max in the log: {} friction step(s)", c.step_times.size());
    if (n_scored != static_cast<long>(c.step_times.size())) {
      out +=
          fmt::format(" ({} scored: a window shorter than {:g} s is not)", n_scored, kMinWindowS);
    }
    out += fmt::format(", band ±{:g} %, RMSE after {:g} s (docs/harness.md, \"Metric rules\")",
                       100.0 * c.metric_options.band, c.metric_options.rmse_skip_s);
  } else {
    out += "; no truth columns: estimates only, no metrics";
  }
  out += ".\n\n";
  if (c.hasTruth()) {
    out +=
        "| estimator | type | converged steps | median delay [s] | max delay [s] | "
        "over-estimation [s] | RMSE | max abs error | update mean [µs] |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  } else {
    out += "| estimator | type | final mu_max | final sigma | update mean [µs] |\n";
    out += "|---|---|---|---|---|\n";
  }
  for (const ComparedEstimator& e : c.estimators) {
    const std::string type = e.type + (e.real_time ? "" : " (offline)");
    if (e.metrics) {
      const StepSummary s = stepSummary(*e.metrics);
      out += fmt::format("| {} | {} | {}/{} | {} | {} | {:.3f} | {} | {} | {} |\n", e.name, type,
                         e.metrics->converged_steps, e.metrics->steps,
                         shortNumber(median(s.delays)), shortNumber(maxOf(s.delays)),
                         s.overestimate_s, shortNumber(e.metrics->rmse, "{:.4f}"),
                         shortNumber(e.metrics->max_abs_error, "{:.4f}"),
                         shortNumber(mean(e.update_us), "{:.1f}"));
    } else {
      const bool any = !e.mu_hat.empty();
      out += fmt::format("| {} | {} | {} | {} | {} |\n", e.name, type,
                         any ? fmt::format("{:.4f}", e.mu_hat.back()) : "–",
                         any ? fmt::format("{:.4f}", e.mu_sigma.back()) : "–",
                         shortNumber(mean(e.update_us), "{:.1f}"));
    }
  }
  if (!c.hasTruth()) return out;
  out +=
      "\nPer friction step (window 0: before the first step; – = not converged or never in "
      "the band):\n\n"
      "| estimator | window | t_s [s] | mu before → after | delay [s] | first entry [s] | "
      "over-estimation [s] |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const ComparedEstimator& e : c.estimators) {
    for (const WindowMetrics& w : e.metrics->windows) {
      out += fmt::format("| {} | {} | {:.3f} | {:.3f} → {:.3f} | {} | {} | {:.3f} |\n", e.name,
                         w.index, w.t_start, w.mu_before, w.mu_after, shortNumber(w.delay_s),
                         shortNumber(w.first_entry_s), w.overestimate_s);
    }
  }
  return out;
}

/// At most about this many rows per curve in the figure (every stride-th row).
constexpr std::size_t kFigurePoints = 4000;

std::string plotComparison(const Comparison& c, const std::string& csv, const std::string& png,
                           const std::string& gnuplot_log, const std::string& format) {
  figureExtension(format);
  for (const std::string& p : {csv, png}) {
    if (p.find('\'') != std::string::npos) return "a path contains a quote: no figure";
  }
  std::string columns;
  for (const ComparedEstimator& e : c.estimators) {
    columns += (columns.empty() ? "" : " ") + e.column;
  }
  const std::string vars = fmt::format(
      "datafile='{}'; outfile='{}'; names='{}'; truth={}; wet={}; stride={}; "
      "format='{}'; scriptdir='{}'",
      csv, png, columns, c.hasTruth() ? 1 : 0, c.wet_class.empty() ? 0 : 1,
      std::max<std::size_t>(1, c.t.size() / kFigurePoints), format, dataPath("scripts"));
  return runGnuplot(vars, dataPath("scripts/plot_compare.gp"), gnuplot_log);
}

}  // namespace motomu::harness
