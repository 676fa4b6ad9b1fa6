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

#include "motomu/core/statistics.hpp"
#include "motomu/harness/information.hpp"

namespace motomu::harness {

using json = nlohmann::ordered_json;

namespace {
json optNum(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

json stats(const std::vector<double>& v) {
  return {{"median", optNum(median(v))}, {"max", optNum(maxOf(v))}};
}

/// stats() and the smallest value: the spread over the seeds that delays.png draws.
json statsWithMin(const std::vector<double>& v) {
  json j = stats(v);
  j["min"] = v.empty() ? json(nullptr) : optNum(*std::min_element(v.begin(), v.end()));
  return j;
}

/// Accumulates one window over runs.
struct WindowAcc {
  int runs = 0, converged = 0;
  std::vector<double> delays, first_entries, overestimates, info_delays, info_delays_unknown_tyre;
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
    if (w->info_delay_unknown_tyre_s) {
      info_delays_unknown_tyre.push_back(*w->info_delay_unknown_tyre_s);
    }
  }
  json toJson() const {
    return {{"runs", runs},
            {"converged", converged},
            {"converged_fraction",
             runs > 0 ? json(static_cast<double>(converged) / runs) : json(nullptr)},
            {"mu_before", optNum(mu_before)},
            {"mu_after", optNum(mu_after)},
            {"delay_s", statsWithMin(delays)},
            {"first_entry_s", stats(first_entries)},
            {"overestimate_s", stats(overestimates)},
            {"info_delay_s", stats(info_delays)},
            {"info_delay_runs", static_cast<int>(info_delays.size())},
            {"info_delay_unknown_tyre_s", stats(info_delays_unknown_tyre)},
            {"info_delay_unknown_tyre_runs", static_cast<int>(info_delays_unknown_tyre.size())}};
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
  // Index 0: the known-tyre bound (info_delay_s), 1: the tyre unknown.
  std::vector<SweepCount> counts[2] = {std::vector<SweepCount>(n_exc),
                                       std::vector<SweepCount>(n_exc)};
  std::vector<std::vector<double>> sweep_info[2] = {std::vector<std::vector<double>>(n_exc),
                                                    std::vector<std::vector<double>>(n_exc)};
  for (int b = 0; b < 2; ++b) {
    for (int x = 0; x < n_exc; ++x) counts[b][x].excitation = info.excitations[x];
  }
  std::vector<std::vector<std::vector<double>>> per_step[2];
  std::vector<std::vector<int>> per_step_runs(info.scenarios.size());
  for (int b = 0; b < 2; ++b) per_step[b].resize(info.scenarios.size());
  for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
    for (int b = 0; b < 2; ++b) per_step[b][s].resize(info.scenarios[s].step_times.size());
    per_step_runs[s].assign(info.scenarios[s].step_times.size(), 0);
  }
  for (const auto& [g, r] : groups) {
    const CaseSpec& c = *group_spec[g];
    const ScenarioInfo& si = info.scenarios[c.scenario];
    const int n_steps = static_cast<int>(si.step_times.size());
    const std::vector<bool> scored = si.scoredWindowFlags();  // kMinWindowS
    for (int b = 0; b < 2; ++b) counts[b][c.excitation_index].total += si.scoredSteps();
    const bool ref = c.excitation_index == info.reference_index;
    if (ref) {
      for (int j = 0; j < n_steps; ++j) {
        if (j + 1 < static_cast<int>(scored.size()) && scored[j + 1])
          ++per_step_runs[c.scenario][j];
      }
    }
    if (!r) continue;
    for (const auto& w : r->metrics.windows) {
      if (w.index < 1) continue;
      for (int b = 0; b < 2; ++b) {
        const std::optional<double>& d = b == 0 ? w.info_delay_s : w.info_delay_unknown_tyre_s;
        if (!d) continue;
        ++counts[b][c.excitation_index].converged;
        sweep_info[b][c.excitation_index].push_back(*d);
        if (ref && w.index <= n_steps) per_step[b][c.scenario][w.index - 1].push_back(*d);
      }
    }
  }
  json steps = json::array();
  std::vector<double> all[2];
  for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
    const std::vector<bool> scored = info.scenarios[s].scoredWindowFlags();
    for (std::size_t j = 0; j < per_step[0][s].size(); ++j) {
      if (j + 1 >= scored.size() || !scored[j + 1]) continue;  // not scored: no entry
      const auto& v = per_step[0][s][j];
      const auto& u = per_step[1][s][j];
      all[0].insert(all[0].end(), v.begin(), v.end());
      all[1].insert(all[1].end(), u.begin(), u.end());
      steps.push_back({{"scenario", info.scenarios[s].name},
                       {"index", static_cast<int>(j + 1)},
                       {"t", info.scenarios[s].step_times[j]},
                       {"runs", per_step_runs[s][j]},
                       {"info_delay_runs", static_cast<int>(v.size())},
                       {"info_delay_s", stats(v)},
                       {"info_delay_unknown_tyre_runs", static_cast<int>(u.size())},
                       {"info_delay_unknown_tyre_s", stats(u)}});
    }
  }
  const auto fraction = [](const SweepCount& n) {
    return n.total > 0 ? json(static_cast<double>(n.converged) / n.total) : json(nullptr);
  };
  json sweep = json::array();
  for (int x = 0; x < info.sweep_size; ++x) {
    sweep.push_back({{"excitation", info.excitations[x]},
                     {"steps", counts[0][x].total},
                     {"info_delay_steps", counts[0][x].converged},
                     {"info_delay_fraction", fraction(counts[0][x])},
                     {"info_delay_median_s", optNum(median(sweep_info[0][x]))},
                     {"info_delay_unknown_tyre_steps", counts[1][x].converged},
                     {"info_delay_unknown_tyre_fraction", fraction(counts[1][x])},
                     {"info_delay_unknown_tyre_median_s", optNum(median(sweep_info[1][x]))}});
  }
  const auto threshold = [&](int b) {
    const std::vector<SweepCount> grid(counts[b].begin(), counts[b].begin() + info.sweep_size);
    return optNum(excitationThreshold(grid, info.required_fraction));
  };
  return {{"steps", steps},
          {"info_delay_s", stats(all[0])},
          {"sweep", sweep},
          {"information_threshold", threshold(0)},
          {"info_delay_unknown_tyre_s", stats(all[1])},
          {"information_threshold_unknown_tyre", threshold(1)},
          {"unknown_tyre_prior_sigma_k", InformationOptions{}.prior_sigma_k}};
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

namespace {

/// The run's settings: seeds, band, metric settings, the excitation grid and the scenarios.
json settingsJson(const RunInfo& info) {
  json scen = json::array();
  for (const auto& s : info.scenarios) {
    scen.push_back({{"name", s.name},
                    {"file", s.file},
                    {"base_seed", s.base_seed},
                    {"duration_s", s.duration_s},
                    {"step_times", s.step_times}});
  }
  return {{"seeds", info.seeds},
          {"band", info.band},
          {"rmse_skip_s", info.rmse_skip_s},
          {"required_fraction", info.required_fraction},
          {"estimator_bike", info.estimator_bike},
          {"random_start_phase", info.random_start_phase},
          {"reference_excitation", info.excitations[info.reference_index]},
          {"sweep", std::vector<double>(info.excitations.begin(),
                                        info.excitations.begin() + info.sweep_size)},
          {"scenarios", scen}};
}

/// Where the time goes (worker seconds, summed over all cases).
json costBreakdown(const RunInfo& info, const std::vector<CaseResult>& results,
                   const std::vector<CaseSpec>& cases) {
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
  return {{"simulation_s", sim}, {"replay_s", replay}, {"update_s", update}};
}

json quantiles(const LogHistogram& h) {
  return json{{"median", h.count() ? json(h.quantile(0.5)) : json(nullptr)},
              {"p99", h.count() ? json(h.quantile(0.99)) : json(nullptr)},
              {"max", h.count() ? json(h.max()) : json(nullptr)},
              {"updates", h.count()}};
}

/// One estimator's summary: fed its cases one by one (add), written by toJson.
class EstimatorSummary {
 public:
  EstimatorSummary(const RunInfo& info, int estimator)
      : info_(info),
        estimator_(estimator),
        acc_(info.scenarios.size()),
        counts_(info.excitations.size()),
        sweep_delays_(info.excitations.size()),
        sweep_first_(info.excitations.size()),
        achieved_(info.excitations.size()),
        sweep_over_(info.excitations.size()),
        sweep_info_(info.excitations.size()),
        sweep_info_tyre_(info.excitations.size()),
        resolution_(1.0 / info.trace_rate_hz) {
    for (std::size_t s = 0; s < info.scenarios.size(); ++s) {
      acc_[s].resize(info.scenarios[s].step_times.size() + 1);
    }
    for (std::size_t x = 0; x < counts_.size(); ++x) counts_[x].excitation = info.excitations[x];
  }

  void add(const CaseSpec& c, const CaseResult& r) {
    comp_all_ += r.compute_s;
    const std::vector<bool> scored = info_.scenarios[c.scenario].scoredWindowFlags();
    if (!r.ok) {
      failed_.push_back({{"id", c.id},
                         {"scenario", info_.scenarios[c.scenario].name},
                         {"seed", c.seed},
                         {"excitation", c.excitation},
                         {"message", r.message}});
    }
    addToSweep(c, r, info_.scenarios[c.scenario].scoredSteps());
    if (c.excitation_index == info_.reference_index) addAtReference(c, r, scored);
  }

  json toJson() const {
    json e;
    e["type"] = info_.estimator_types[estimator_];
    // False for an offline reference (full-information): not a real-time estimator.
    e["real_time"] = estimator_ < static_cast<int>(info_.estimator_real_time.size())
                         ? static_cast<bool>(info_.estimator_real_time[estimator_])
                         : true;
    e["reference_excitation"] = info_.excitations[info_.reference_index];
    writeSteps(e);
    writeReferenceStatistics(e);
    writeSweep(e);
    writeInformation(e);
    e["failed_cases"] = failed_;
    return e;
  }

 private:
  /// Sweep counts at every excitation, and the bound check over all converged steps: delay
  /// below the information delay by more than the trace resolution (or converged where the
  /// bound has no delay).
  /// `n_steps`: the scenario's scored steps (ScenarioInfo::scoredSteps).
  void addToSweep(const CaseSpec& c, const CaseResult& r, int n_steps) {
    const int x = c.excitation_index;
    counts_[x].total += n_steps;
    if (!r.ok) return;
    for (const auto& w : r.metrics.windows) {
      if (w.index < 1) continue;
      if (w.converged) {
        ++counts_[x].converged;
        sweep_delays_[x].push_back(*w.delay_s);
      }
      if (w.first_entry_s) sweep_first_[x].push_back(*w.first_entry_s);
      if (w.downward()) sweep_over_[x].push_back(w.overestimate_s);
      if (w.info_delay_s) sweep_info_[x].push_back(*w.info_delay_s);
      if (w.info_delay_unknown_tyre_s) sweep_info_tyre_[x].push_back(*w.info_delay_unknown_tyre_s);
      if (w.converged && w.info_delay_unknown_tyre_s &&
          *w.delay_s < *w.info_delay_unknown_tyre_s - resolution_) {
        ++below_tyre_;
      }
      if (w.converged) {
        ++compared_;
        if (!w.info_delay_s || *w.delay_s < *w.info_delay_s - resolution_) {
          ++below_;
          if (*w.delay_s <= resolution_) ++below_at_step_;
        }
      }
      if (x == info_.reference_index && w.info_delay_s) {
        ref_info_delays_.push_back(*w.info_delay_s);
        if (w.converged) ref_delays_informed_.push_back(*w.delay_s);
      }
      if (x == info_.reference_index && w.info_delay_unknown_tyre_s) {
        ref_info_tyre_.push_back(*w.info_delay_unknown_tyre_s);
        if (w.converged) ref_delays_informed_tyre_.push_back(*w.delay_s);
      }
    }
    for (double a : r.achieved_excitation) achieved_[x].push_back(a);
  }

  /// Per step (and the initial window), errors, timing and statuses at the reference excitation.
  /// `scored`: the scenario's scoredWindowFlags() (a window not scored is no step of any run).
  void addAtReference(const CaseSpec& c, const CaseResult& r, const std::vector<bool>& scored) {
    for (int j = 0; j < static_cast<int>(scored.size()); ++j) {
      if (!scored[j]) continue;
      const WindowMetrics* w = r.ok ? findWindow(r, j) : nullptr;
      if (r.ok) {
        acc_[c.scenario][j].add(w);
      } else {
        acc_[c.scenario][j].addFailed();
      }
      if (j >= 1) {
        if (r.ok && w && w->downward()) downward_over_.push_back(w->overestimate_s);
        if (r.ok) {
          all_steps_.add(w);
        } else {
          all_steps_.addFailed();
        }
      }
    }
    if (r.ok) {
      if (r.metrics.rmse) {
        rmses_.push_back(*r.metrics.rmse);
        max_errors_.push_back(r.metrics.max_abs_error.value_or(NAN));
      } else {
        ++rmse_invalid_;
      }
    }
    update_us_.merge(r.update_us);
    solve_us_.merge(r.solve_us);
    iterations_.merge(r.iterations);
    sim_s_ += r.simulated_s;
    comp_s_ += r.compute_s;
    for (const auto& [k, v] : r.statuses) statuses_[k] += v;
  }

  void writeSteps(json& e) const {
    json steps = json::array();
    json initial = json::array();
    for (std::size_t s = 0; s < info_.scenarios.size(); ++s) {
      const ScenarioInfo& si = info_.scenarios[s];
      const std::vector<bool> scored = si.scoredWindowFlags();
      for (std::size_t j = 0; j < acc_[s].size(); ++j) {
        if (j >= scored.size() || !scored[j]) continue;  // shorter than kMinWindowS
        json st;
        st["scenario"] = si.name;
        st["index"] = static_cast<int>(j);
        st["t"] = j == 0 ? 0.0 : si.step_times[j - 1];
        st["lambda_before"] = j <= 1 ? si.initial_lambda : si.step_lambda[j - 2];
        st["lambda_after"] = j == 0 ? si.initial_lambda : si.step_lambda[j - 1];
        st.update(acc_[s][j].toJson());
        (j == 0 ? initial : steps).push_back(st);
      }
    }
    e["steps"] = steps;
    e["initial"] = initial;
  }

  void writeReferenceStatistics(json& e) const {
    e["runs"] = all_steps_.runs;
    e["converged_steps"] = all_steps_.converged;
    e["converged_fraction"] =
        all_steps_.runs > 0 ? json(static_cast<double>(all_steps_.converged) / all_steps_.runs)
                            : json(nullptr);
    e["delay_s"] = stats(all_steps_.delays);
    e["first_entry_s"] = stats(all_steps_.first_entries);
    e["overestimate_s"] = {{"downward_steps", static_cast<int>(downward_over_.size())},
                           {"median", optNum(median(downward_over_))},
                           {"mean", optNum(mean(downward_over_))},
                           {"max", optNum(maxOf(downward_over_))}};
    e["rmse"] = optNum(median(rmses_));
    e["rmse_max"] = optNum(maxOf(rmses_));
    e["max_abs_error"] = optNum(maxOf(max_errors_));
    e["rmse_invalid_runs"] = rmse_invalid_;
    e["update_us"] = quantiles(update_us_);
    // The subset of updates that ran a solver (iterations > 0): the MHE's solves.
    e["solve_update_us"] = quantiles(solve_us_);
    const auto it_med = iterations_.median();
    const auto it_max = iterations_.max();
    e["iterations"] = {{"median", it_med ? json(*it_med) : json(nullptr)},
                       {"max", it_max ? json(*it_max) : json(nullptr)}};
    e["real_time_factor"] = comp_s_ > 0 ? json(sim_s_ / comp_s_) : json(nullptr);
    e["compute_s"] = comp_all_;
    e["statuses"] = statuses_;
  }

  void writeSweep(json& e) const {
    json sweep = json::array();
    for (int x = 0; x < info_.sweep_size; ++x) {
      const SweepCount& n = counts_[x];
      sweep.push_back(
          {{"excitation", info_.excitations[x]},
           {"converged", n.converged},
           {"steps", n.total},
           {"converged_fraction",
            n.total > 0 ? json(static_cast<double>(n.converged) / n.total) : json(nullptr)},
           {"delay_median_s", optNum(median(sweep_delays_[x]))},
           {"first_entry_median_s", optNum(median(sweep_first_[x]))},
           {"overestimate_median_s", optNum(median(sweep_over_[x]))},
           {"overestimate_max_s", optNum(maxOf(sweep_over_[x]))},
           {"info_delay_steps", static_cast<int>(sweep_info_[x].size())},
           {"info_delay_median_s", optNum(median(sweep_info_[x]))},
           {"achieved_excitation_median", optNum(median(achieved_[x]))},
           {"info_delay_unknown_tyre_steps", static_cast<int>(sweep_info_tyre_[x].size())},
           {"info_delay_unknown_tyre_median_s", optNum(median(sweep_info_tyre_[x]))}});
    }
    e["sweep"] = sweep;
    const std::vector<SweepCount> grid(counts_.begin(), counts_.begin() + info_.sweep_size);
    e["excitation_threshold"] = optNum(excitationThreshold(grid, info_.required_fraction));
  }

  void writeInformation(json& e) const {
    const auto md = median(ref_delays_informed_);
    const auto mi = median(ref_info_delays_);
    const auto mdt = median(ref_delays_informed_tyre_);
    const auto mit = median(ref_info_tyre_);
    e["information"] = {
        {"converged_steps", compared_},
        {"below_bound", below_},
        {"below_bound_at_step", below_at_step_},
        {"below_bound_fraction",
         compared_ > 0 ? json(static_cast<double>(below_) / compared_) : json(nullptr)},
        {"below_bound_fraction_after_step",
         compared_ > 0 ? json(static_cast<double>(below_ - below_at_step_) / compared_)
                       : json(nullptr)},
        {"delay_ratio", md && mi && *mi > 0.0 ? json(*md / *mi) : json(nullptr)},
        {"below_bound_unknown_tyre", below_tyre_},
        {"delay_ratio_unknown_tyre", mdt && mit && *mit > 0.0 ? json(*mdt / *mit) : json(nullptr)}};
  }

  const RunInfo& info_;
  int estimator_;
  // At the reference excitation: per scenario and window, over all steps, errors, timing.
  std::vector<std::vector<WindowAcc>> acc_;
  WindowAcc all_steps_;
  std::vector<double> rmses_, max_errors_, downward_over_;
  int rmse_invalid_ = 0;
  LogHistogram update_us_, solve_us_;
  IntHistogram iterations_;
  double sim_s_ = 0.0, comp_s_ = 0.0, comp_all_ = 0.0;
  std::map<std::string, long> statuses_;
  json failed_ = json::array();
  // Per excitation index.
  std::vector<SweepCount> counts_;
  std::vector<std::vector<double>> sweep_delays_, sweep_first_, achieved_, sweep_over_, sweep_info_,
      sweep_info_tyre_;
  // The information-bound check.
  double resolution_;
  int compared_ = 0, below_ = 0, below_at_step_ = 0, below_tyre_ = 0;
  std::vector<double> ref_delays_informed_, ref_info_delays_;
  std::vector<double> ref_delays_informed_tyre_, ref_info_tyre_;
};

}  // namespace

json buildSummary(const RunInfo& info, std::vector<CaseResult> results_in, double wall_time_s,
                  int jobs) {
  const std::vector<CaseResult> results = orderResults(info, std::move(results_in));
  const std::vector<CaseSpec> cases = enumerateCases(info);
  json summary;
  summary["suite"] = info.suite_name;
  summary["suite_file"] = info.suite_file;
  summary["settings"] = settingsJson(info);
  int failed_total = 0;
  for (const auto& r : results) failed_total += r.ok ? 0 : 1;
  summary["cases"] = {{"total", static_cast<int>(results.size())}, {"failed", failed_total}};
  summary["wall_time_s"] = wall_time_s;
  summary["jobs"] = jobs;
  summary["cost_breakdown"] = costBreakdown(info, results, cases);
  json estimators = json::object();
  for (int m = 0; m < static_cast<int>(info.estimator_names.size()); ++m) {
    EstimatorSummary e(info, m);
    for (const CaseSpec& c : cases) {
      if (c.estimator == m) e.add(c, results[c.id]);
    }
    estimators[info.estimator_names[m]] = e.toJson();
  }
  summary["estimators"] = estimators;
  summary["information"] = informationSummary(info, results, cases);
  return summary;
}

}  // namespace motomu::harness
