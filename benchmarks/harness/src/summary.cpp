/// @file summary.cpp
/// Aggregation rules (docs/harness.md, "Summary"):
///  - reference: the cases at the reference excitation, all scenarios and seeds;
///  - per step: converged fraction = converged runs / runs (failed cases are runs that did not
///    converge); delay median/max over the converged runs only (null if none converged);
///    first-entry median/max over the runs that entered the band at all;
///  - over all steps: the same over every (step, seed) pair; the initial window (index 0,
///    before the first friction step) is reported separately and never counted;
///  - rmse: median over the reference runs of the per-run RMSE after the first rmse_skip_s
///    seconds (runs without a finite RMSE are counted in rmse_invalid_runs, not in the median);
///  - sweep: per grid value, converged / total over all steps, seeds and scenarios; the
///    excitation threshold per excitationThreshold();
///  - safety: over-estimation time (mu_hat > (1 + band) mu_max) per step over the runs that did
///    not fail, median/max; over all downward steps (mu_after < mu_before) median/mean/max; per
///    sweep value the median and max over the downward steps of all seeds;
///  - cost: update wall time quantiles from the merged histograms of the reference runs,
///    iterations median/max, real-time factor = simulated s / compute s (reference runs).
#include "motomu/harness/summary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motomu::harness {

using json = nlohmann::ordered_json;

namespace {
json optNum(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

json stats(const std::vector<double>& v) {
  return {{"median", optNum(median(v))}, {"max", optNum(maxOf(v))}};
}

/// Accumulates one window over runs.
struct WindowAcc {
  int runs = 0, converged = 0;
  std::vector<double> delays, first_entries, overestimates, info_delays;
  std::optional<double> mu_before, mu_after;
  void addFailed() { ++runs; }
  void add(const WindowMetrics* w) {
    ++runs;
    if (!w) return;
    if (!mu_before) {
      mu_before = w->mu_before;
      mu_after = w->mu_after;
    }
    if (w->converged) {
      ++converged;
      delays.push_back(*w->delay_s);
    }
    if (w->first_entry_s) first_entries.push_back(*w->first_entry_s);
    overestimates.push_back(w->overestimate_s);
    if (w->info_delay_s) info_delays.push_back(*w->info_delay_s);
  }
  json toJson() const {
    return {{"runs", runs},
            {"converged", converged},
            {"converged_fraction",
             runs > 0 ? json(static_cast<double>(converged) / runs) : json(nullptr)},
            {"mu_before", optNum(mu_before)},
            {"mu_after", optNum(mu_after)},
            {"delay_s", stats(delays)},
            {"first_entry_s", stats(first_entries)},
            {"overestimate_s", stats(overestimates)},
            {"info_delay_s", stats(info_delays)},
            {"info_delay_runs", static_cast<int>(info_delays.size())}};
  }
};

/// Mean of the values; nullopt if empty.
std::optional<double> mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

const WindowMetrics* findWindow(const CaseResult& r, int index) {
  for (const auto& w : r.metrics.windows) {
    if (w.index == index) return &w;
  }
  return nullptr;
}

json stripRec(const json& j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(kTimingKeys.begin(), kTimingKeys.end(), it.key()) != kTimingKeys.end()) {
        continue;
      }
      out[it.key()] = stripRec(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& x : j) out.push_back(stripRec(x));
    return out;
  }
  return j;
}
}  // namespace

/// The bound per step and per sweep value from one result per simulation group (the first
/// case that did not fail; the bound is the same for every estimator of a group). A group
/// whose every case failed has no information delay for any step.
static json informationSummary(const RunInfo& info, const std::vector<CaseResult>& results,
                               const std::vector<CaseSpec>& cases) {
  const int n_exc = static_cast<int>(info.excitations.size());
  std::map<int, const CaseResult*> groups;  // group -> first ok result (or nullptr)
  std::map<int, const CaseSpec*> group_spec;
  for (const CaseSpec& c : cases) {
    if (!group_spec.count(c.group)) {
      group_spec[c.group] = &c;
      groups[c.group] = nullptr;
    }
    if (!groups[c.group] && results[c.id].ok) groups[c.group] = &results[c.id];
  }
  std::vector<SweepCount> counts(n_exc);
  std::vector<std::vector<double>> sweep_info(n_exc);
  for (int x = 0; x < n_exc; ++x) counts[x].excitation = info.excitations[x];
  std::vector<std::vector<std::vector<double>>> per_step(info.scenarios.size());
  std::vector<std::vector<int>> per_step_runs(info.scenarios.size());
  for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
    per_step[s].resize(info.scenarios[s].step_times.size());
    per_step_runs[s].assign(info.scenarios[s].step_times.size(), 0);
  }
  for (const auto& [g, r] : groups) {
    const CaseSpec& c = *group_spec[g];
    const int n_steps = static_cast<int>(info.scenarios[c.scenario].step_times.size());
    counts[c.excitation_index].total += n_steps;
    const bool ref = c.excitation_index == info.reference_index;
    if (ref) {
      for (int j = 0; j < n_steps; ++j) ++per_step_runs[c.scenario][j];
    }
    if (!r) continue;
    for (const auto& w : r->metrics.windows) {
      if (w.index < 1 || !w.info_delay_s) continue;
      ++counts[c.excitation_index].converged;
      sweep_info[c.excitation_index].push_back(*w.info_delay_s);
      if (ref && w.index <= n_steps) per_step[c.scenario][w.index - 1].push_back(*w.info_delay_s);
    }
  }
  json steps = json::array();
  std::vector<double> all;
  for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
    for (std::size_t j = 0; j < per_step[s].size(); ++j) {
      const auto& v = per_step[s][j];
      all.insert(all.end(), v.begin(), v.end());
      steps.push_back({{"scenario", info.scenarios[s].name},
                       {"index", static_cast<int>(j + 1)},
                       {"t", info.scenarios[s].step_times[j]},
                       {"runs", per_step_runs[s][j]},
                       {"info_delay_runs", static_cast<int>(v.size())},
                       {"info_delay_s", stats(v)}});
    }
  }
  json sweep = json::array();
  for (int x = 0; x < info.sweep_size; ++x) {
    sweep.push_back(
        {{"excitation", info.excitations[x]},
         {"steps", counts[x].total},
         {"info_delay_steps", counts[x].converged},
         {"info_delay_fraction",
          counts[x].total > 0 ? json(static_cast<double>(counts[x].converged) / counts[x].total)
                              : json(nullptr)},
         {"info_delay_median_s", optNum(median(sweep_info[x]))}});
  }
  const std::vector<SweepCount> grid(counts.begin(), counts.begin() + info.sweep_size);
  return {{"steps", steps},
          {"info_delay_s", stats(all)},
          {"sweep", sweep},
          {"information_threshold", optNum(excitationThreshold(grid, info.required_fraction))}};
}

json stripTiming(const json& summary) { return stripRec(summary); }

std::vector<CaseResult> orderResults(const RunInfo& info, std::vector<CaseResult> results) {
  const int n = info.caseCount();
  std::sort(results.begin(), results.end(),
            [](const CaseResult& a, const CaseResult& b) { return a.id < b.id; });
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].id != static_cast<int>(i)) {
      throw std::invalid_argument(results[i].id < static_cast<int>(i)
                                      ? "case " + std::to_string(results[i].id) +
                                            " appears more than once"
                                      : "case " + std::to_string(i) + " is missing");
    }
  }
  if (static_cast<int>(results.size()) != n) {
    throw std::invalid_argument("results cover " + std::to_string(results.size()) + " of " +
                                std::to_string(n) + " cases (case " +
                                std::to_string(results.size()) + " is missing)");
  }
  return results;
}

json buildSummary(const RunInfo& info, std::vector<CaseResult> results_in, double wall_time_s,
                  int jobs) {
  const std::vector<CaseResult> results = orderResults(info, std::move(results_in));
  const std::vector<CaseSpec> cases = enumerateCases(info);
  const int m_count = static_cast<int>(info.estimator_names.size());
  const int n_exc = static_cast<int>(info.excitations.size());

  json summary;
  summary["suite"] = info.suite_name;
  summary["suite_file"] = info.suite_file;
  json scen = json::array();
  for (const auto& s : info.scenarios) {
    scen.push_back({{"name", s.name},
                    {"file", s.file},
                    {"base_seed", s.base_seed},
                    {"duration_s", s.duration_s},
                    {"step_times", s.step_times}});
  }
  summary["settings"] = {{"seeds", info.seeds},
                         {"band", info.band},
                         {"rmse_skip_s", info.rmse_skip_s},
                         {"required_fraction", info.required_fraction},
                         {"reference_excitation", info.excitations[info.reference_index]},
                         {"sweep", std::vector<double>(info.excitations.begin(),
                                                       info.excitations.begin() + info.sweep_size)},
                         {"scenarios", scen}};
  int failed_total = 0;
  for (const auto& r : results) failed_total += r.ok ? 0 : 1;
  summary["cases"] = {{"total", static_cast<int>(results.size())}, {"failed", failed_total}};
  summary["wall_time_s"] = wall_time_s;
  summary["jobs"] = jobs;
  // Where the time goes (worker seconds, summed over all cases).
  {
    double sim = 0.0;
    json replay = json::object(), update = json::object();
    for (const auto& n : info.estimator_names) {
      replay[n] = 0.0;
      update[n] = 0.0;
    }
    for (const auto& r : results) {
      sim += r.simulation_s;
      const std::string& n = info.estimator_names[cases[r.id].estimator];
      replay[n] = replay[n].get<double>() + r.replay_s;
      update[n] = update[n].get<double>() + r.compute_s;
    }
    summary["cost_breakdown"] = {{"simulation_s", sim}, {"replay_s", replay}, {"update_s", update}};
  }

  json estimators = json::object();
  for (int m = 0; m < m_count; ++m) {
    json e;
    e["type"] = info.estimator_types[m];
    // False for an offline reference (full-information): not a real-time estimator.
    e["real_time"] = m < static_cast<int>(info.estimator_real_time.size())
                         ? static_cast<bool>(info.estimator_real_time[m])
                         : true;
    e["reference_excitation"] = info.excitations[info.reference_index];

    // Per step (and the initial window) at the reference excitation.
    std::vector<std::vector<WindowAcc>> acc(info.scenarios.size());
    for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
      acc[s].resize(info.scenarios[s].step_times.size() + 1);
    }
    WindowAcc all_steps;
    std::vector<double> rmses, max_errors;
    int rmse_invalid = 0;
    LogHistogram update_us, solve_us;
    IntHistogram iterations;
    double sim_s = 0.0, comp_s = 0.0, comp_all = 0.0;
    std::map<std::string, long> statuses;
    json failed = json::array();
    // Sweep counts per excitation index.
    std::vector<SweepCount> counts(n_exc);
    std::vector<std::vector<double>> sweep_delays(n_exc), sweep_first(n_exc), achieved(n_exc),
        sweep_over(n_exc), sweep_info(n_exc);
    std::vector<double> downward_over;
    // The bound check over all converged steps: delay below the information delay by more
    // than the trace resolution (or converged where the bound has no delay).
    const double resolution = 1.0 / info.trace_rate_hz;
    int compared = 0, below = 0, below_at_step = 0;
    std::vector<double> ref_delays_informed,
        ref_info_delays;  // over-estimation times of the downward steps
    for (int x = 0; x < n_exc; ++x) counts[x].excitation = info.excitations[x];

    for (const CaseSpec& c : cases) {
      if (c.estimator != m) continue;
      const CaseResult& r = results[c.id];
      comp_all += r.compute_s;
      const int n_steps = static_cast<int>(info.scenarios[c.scenario].step_times.size());
      if (!r.ok) {
        failed.push_back({{"id", c.id},
                          {"scenario", info.scenarios[c.scenario].name},
                          {"seed", c.seed},
                          {"excitation", c.excitation},
                          {"message", r.message}});
      }
      // Sweep.
      counts[c.excitation_index].total += n_steps;
      if (r.ok) {
        for (const auto& w : r.metrics.windows) {
          if (w.index < 1) continue;
          if (w.converged) {
            ++counts[c.excitation_index].converged;
            sweep_delays[c.excitation_index].push_back(*w.delay_s);
          }
          if (w.first_entry_s) sweep_first[c.excitation_index].push_back(*w.first_entry_s);
          if (w.downward()) sweep_over[c.excitation_index].push_back(w.overestimate_s);
          if (w.info_delay_s) sweep_info[c.excitation_index].push_back(*w.info_delay_s);
          if (w.converged) {
            ++compared;
            if (!w.info_delay_s || *w.delay_s < *w.info_delay_s - resolution) {
              ++below;
              if (*w.delay_s <= resolution) ++below_at_step;
            }
          }
          if (c.excitation_index == info.reference_index && w.info_delay_s) {
            ref_info_delays.push_back(*w.info_delay_s);
            if (w.converged) ref_delays_informed.push_back(*w.delay_s);
          }
        }
        for (double a : r.achieved_excitation) achieved[c.excitation_index].push_back(a);
      }
      if (c.excitation_index != info.reference_index) continue;
      // Reference excitation.
      for (int j = 0; j <= n_steps; ++j) {
        const WindowMetrics* w = r.ok ? findWindow(r, j) : nullptr;
        if (r.ok) {
          acc[c.scenario][j].add(w);
        } else {
          acc[c.scenario][j].addFailed();
        }
        if (j >= 1) {
          if (r.ok && w && w->downward()) downward_over.push_back(w->overestimate_s);
          if (r.ok) {
            all_steps.add(w);
          } else {
            all_steps.addFailed();
          }
        }
      }
      if (r.ok) {
        if (r.metrics.rmse) {
          rmses.push_back(*r.metrics.rmse);
          max_errors.push_back(r.metrics.max_abs_error.value_or(NAN));
        } else {
          ++rmse_invalid;
        }
      }
      update_us.merge(r.update_us);
      solve_us.merge(r.solve_us);
      iterations.merge(r.iterations);
      sim_s += r.simulated_s;
      comp_s += r.compute_s;
      for (const auto& [k, v] : r.statuses) statuses[k] += v;
    }

    json steps = json::array();
    json initial = json::array();
    for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
      const ScenarioInfo& si = info.scenarios[s];
      for (std::size_t j = 0; j < acc[s].size(); ++j) {
        json st;
        st["scenario"] = si.name;
        st["index"] = static_cast<int>(j);
        st["t"] = j == 0 ? 0.0 : si.step_times[j - 1];
        st["lambda_before"] = j <= 1 ? si.initial_lambda : si.step_lambda[j - 2];
        st["lambda_after"] = j == 0 ? si.initial_lambda : si.step_lambda[j - 1];
        st.update(acc[s][j].toJson());
        (j == 0 ? initial : steps).push_back(st);
      }
    }
    e["steps"] = steps;
    e["initial"] = initial;
    e["runs"] = all_steps.runs;
    e["converged_steps"] = all_steps.converged;
    e["converged_fraction"] = all_steps.runs > 0
                                  ? json(static_cast<double>(all_steps.converged) / all_steps.runs)
                                  : json(nullptr);
    e["delay_s"] = stats(all_steps.delays);
    e["first_entry_s"] = stats(all_steps.first_entries);
    e["overestimate_s"] = {{"downward_steps", static_cast<int>(downward_over.size())},
                           {"median", optNum(median(downward_over))},
                           {"mean", optNum(mean(downward_over))},
                           {"max", optNum(maxOf(downward_over))}};
    e["rmse"] = optNum(median(rmses));
    e["rmse_max"] = optNum(maxOf(rmses));
    e["max_abs_error"] = optNum(maxOf(max_errors));
    e["rmse_invalid_runs"] = rmse_invalid;
    auto quantiles = [](const LogHistogram& h) {
      return json{{"median", h.count() ? json(h.quantile(0.5)) : json(nullptr)},
                  {"p99", h.count() ? json(h.quantile(0.99)) : json(nullptr)},
                  {"max", h.count() ? json(h.max()) : json(nullptr)},
                  {"updates", h.count()}};
    };
    e["update_us"] = quantiles(update_us);
    // The subset of updates that ran a solver (iterations > 0): the MHE's solves.
    e["solve_update_us"] = quantiles(solve_us);
    const auto it_med = iterations.median();
    const auto it_max = iterations.max();
    e["iterations"] = {{"median", it_med ? json(*it_med) : json(nullptr)},
                       {"max", it_max ? json(*it_max) : json(nullptr)}};
    e["real_time_factor"] = comp_s > 0 ? json(sim_s / comp_s) : json(nullptr);
    e["compute_s"] = comp_all;
    e["statuses"] = statuses;

    json sweep = json::array();
    for (int x = 0; x < info.sweep_size; ++x) {
      sweep.push_back(
          {{"excitation", info.excitations[x]},
           {"converged", counts[x].converged},
           {"steps", counts[x].total},
           {"converged_fraction",
            counts[x].total > 0 ? json(static_cast<double>(counts[x].converged) / counts[x].total)
                                : json(nullptr)},
           {"delay_median_s", optNum(median(sweep_delays[x]))},
           {"first_entry_median_s", optNum(median(sweep_first[x]))},
           {"overestimate_median_s", optNum(median(sweep_over[x]))},
           {"overestimate_max_s", optNum(maxOf(sweep_over[x]))},
           {"info_delay_steps", static_cast<int>(sweep_info[x].size())},
           {"info_delay_median_s", optNum(median(sweep_info[x]))},
           {"achieved_excitation_median", optNum(median(achieved[x]))}});
    }
    e["sweep"] = sweep;
    const std::vector<SweepCount> grid(counts.begin(), counts.begin() + info.sweep_size);
    e["excitation_threshold"] = optNum(excitationThreshold(grid, info.required_fraction));
    {
      const auto md = median(ref_delays_informed);
      const auto mi = median(ref_info_delays);
      e["information"] = {
          {"converged_steps", compared},
          {"below_bound", below},
          {"below_bound_at_step", below_at_step},
          {"below_bound_fraction",
           compared > 0 ? json(static_cast<double>(below) / compared) : json(nullptr)},
          {"below_bound_fraction_after_step",
           compared > 0 ? json(static_cast<double>(below - below_at_step) / compared)
                        : json(nullptr)},
          {"delay_ratio", md && mi && *mi > 0.0 ? json(*md / *mi) : json(nullptr)}};
    }
    e["failed_cases"] = failed;
    estimators[info.estimator_names[m]] = e;
  }
  summary["estimators"] = estimators;
  summary["information"] = informationSummary(info, results, cases);
  return summary;
}

}  // namespace motomu::harness
