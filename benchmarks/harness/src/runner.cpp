/// @file runner.cpp
/// Suite loading (RunInfo), case execution (simulate once per group, replay every estimator),
/// tasks, `motomu run` and `motomu merge` logic. Rules in docs/harness.md.
#include "motomu/harness/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/path_checks.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/information.hpp"
#include "motomu/harness/report.hpp"
#include "motomu/harness/summary.hpp"
#include "motomu/simulation/road_signal.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/wrappers/fused_estimator.hpp"

namespace motomu::harness {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Friction steps of a scenario: schedule entries with t > 0 that change lambda_mux (1 before
/// the first entry), at most at the end of the run.
ScenarioInfo scenarioInfo(const Scenario& sc, long long base_seed) {
  ScenarioInfo info;
  info.file = sc.source;
  info.name = sc.name;
  info.base_seed = base_seed;
  info.duration_s = sc.duration;
  double lambda = 1.0;
  for (const auto& f : sc.friction) {
    if (f.t <= 0.0) {
      lambda = f.lambda_mux;
      info.initial_lambda = lambda;
      continue;
    }
    if (f.t > sc.duration) break;
    if (f.lambda_mux == lambda) continue;
    info.step_times.push_back(f.t);
    info.step_lambda.push_back(f.lambda_mux);
    lambda = f.lambda_mux;
  }
  return info;
}

/// mu-kappa curves of both tyres of the first scenario at their static loads, for every
/// lambda_mux of its schedule (1.0 included), kappa in [-0.3, 0.3].
std::vector<TyreCurve> tyreCurves(const Scenario& sc, const ScenarioInfo& si) {
  std::set<double> lambdas = {1.0, si.initial_lambda};
  for (double l : si.step_lambda) lambdas.insert(l);
  const WheelLoads<double> loads = loadsFromAcceleration(sc.bike, 0.0);
  std::vector<TyreCurve> out;
  for (auto it = lambdas.rbegin(); it != lambdas.rend(); ++it) {
    for (int wheel : {1, 2}) {
      MfTyre tyre = wheel == 1 ? sc.front_tyre : sc.rear_tyre;
      tyre.setScaling("LMUX", *it);
      TyreCurve c;
      c.tyre = wheel == 1 ? "front" : "rear";
      c.fz = wheel == 1 ? loads.front : loads.rear;
      c.lambda_mux = *it;
      for (int k = -120; k <= 120; ++k) {
        const double kappa = k * 0.0025;
        const auto f = pureLongitudinalForce<double>(tyre, c.fz, kappa, 0.0, sc.initial_speed);
        c.kappa.push_back(kappa);
        c.mu.push_back(f.fx / c.fz);
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

/// FNV-1a 64-bit hash of a file's bytes as 16 hex digits ("unreadable" if it cannot be read).
std::string fileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  std::uint64_t h = 1469598103934665603ULL;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;
    }
  }
  return fmt::format("{:016x}", h);
}

/// Files named by string values of an estimator config (tyre files, nested configs), resolved
/// relative to the config file; only existing regular files.
void namedFiles(const YAML::Node& node, const std::string& config_file,
                std::set<std::string>* out) {
  if (node.IsScalar()) {
    const std::string& v = node.Scalar();
    if (v.empty() || v.size() > 4096) return;
    std::error_code ec;
    const std::string p = resolvePath(v, config_file);
    if (fs::is_regular_file(p, ec)) out->insert(p);
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) namedFiles(it->second, config_file, out);
  } else if (node.IsSequence()) {
    for (const auto& n : node) namedFiles(n, config_file, out);
  }
}

std::string describeEvents(const SimulationResult& sim) {
  std::string s;
  for (const auto& e : sim.events) {
    if (e.type != SimulationEventType::kWheelie && e.type != SimulationEventType::kStoppie) {
      continue;
    }
    if (!s.empty()) s += "; ";
    s += fmt::format("{} at t = {:.3f} s", toString(e.type), e.t);
  }
  return s;
}

/// The replay's trace, decimated to `rate_hz`: a sample is kept when it reaches the next
/// output time.
/// The plant tyre's LKX of wheel w (0 front, 1 rear) at `time`: the constant scaling or the
/// scenario's tyre schedule.
double plantLkx(const Scenario& scn, int w, double time) {
  const TyreScalingSchedule sched(scn.tyre_schedule);
  const double v = sched.at(time, w == 0 ? "front" : "rear", "LKX");
  return std::isfinite(v) ? v : (w == 0 ? scn.front_tyre.lkx : scn.rear_tyre.lkx);
}

/// The trace of one case, decimated to rate_hz; `stiffness` (empty, or one estimate per sample)
/// gives the k columns.
std::vector<TraceRow> decimatedTrace(const SimulationResult& sim, const Scenario& scn,
                                     const std::vector<double>& t,
                                     const std::vector<double>& mu_true,
                                     const std::vector<double>& mu_hat,
                                     const std::vector<double>& sigma,
                                     const std::vector<Estimate>& stiffness, double rate_hz) {
  const MeasurementLog& log = sim.log;
  const std::size_t n = t.size();
  std::vector<TraceRow> trace;
  // Decimated to trace_rate_hz: a sample is kept when it reaches the next output time.
  const double dt = 1.0 / rate_hz;
  double next_t = t.front();
  std::size_t seg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] + 1e-9 < next_t) continue;
    next_t += dt * std::max(1.0, std::floor((t[i] + 1e-9 - next_t) / dt) + 1.0);
    while (seg + 1 < sim.segments.size() && sim.segments[seg + 1].t_start <= t[i]) ++seg;
    TraceRow row;
    row.t = t[i];
    row.mu_true = mu_true[i];
    row.mu_hat = mu_hat[i];
    row.mu_sigma = sigma[i];
    row.mu1 = log.truth[i].mu1;
    row.mu2 = log.truth[i].mu2;
    row.T1 = log.samples[i].T1;
    row.T2 = log.samples[i].T2;
    row.lambda_mux = log.truth[i].lambda_mux;
    if (!stiffness.empty()) {
      const Estimate& e = stiffness[i];
      const int b = e.stiffness_count == 2 ? 1 : 0;
      row.k1 = e.stiffness[0];
      row.k2 = e.stiffness[b];
      row.k1_sigma = e.stiffness_sigma[0];
      row.k2_sigma = e.stiffness_sigma[b];
    }
    row.lkx1 = plantLkx(scn, 0, t[i]);
    row.lkx2 = plantLkx(scn, 1, t[i]);
    row.excitation = sim.segments.empty() || sim.segments[seg].t_start > t[i]
                         ? 0.0
                         : sim.segments[seg].excitation_log;
    trace.push_back(row);
  }
  return trace;
}

}  // namespace

/// Per worker process: the noise-free truth of the last (scenario, excitation) and the log of
/// the last group. Groups are numbered seed-fastest, so a worker's consecutive tasks mostly share
/// the truth, and every seed costs only the sensor model (resample(), bit-identical to
/// simulate(), simulation/simulation.hpp).
struct SuiteRunner::Cache {
  int truth_scenario = -1;
  int truth_excitation = -1;
  std::shared_ptr<const SimulationResult> truth;
  std::string truth_error;
  int group = -1;
  std::shared_ptr<const SimulationResult> sim;
  std::string error;
  /// Truths simulated ahead by precomputeTruths(), per (scenario, excitation index).
  std::map<std::pair<int, int>, std::shared_ptr<const SimulationResult>> truths;
  std::map<std::pair<int, int>, std::string> truth_errors;
  /// Information delays of the last bound computed (docs/information.md): per friction step,
  /// keyed by (scenario, excitation) when the seed only resamples the sensor noise (the bound
  /// depends on the truth and the noise sigmas, not on the noise draw), else by group.
  int info_scenario = -1, info_excitation = -1, info_group = -1;
  std::vector<std::optional<double>> info_delays;
  std::vector<std::optional<double>> info_delays_unknown_tyre;  ///< the same, tyre unknown
  double info_s = 0.0;  ///< wall time of the last bound computation
  /// Wetness classifier windows of the group's run, per classifier model file.
  std::map<std::string, std::vector<wetness::WetnessEstimate>> windows;
};

SuiteRunner::SuiteRunner(const Suite& suite) : suite_(suite), cache_(new Cache) {
  // Absolute paths: shards started from different directories must describe the same run.
  auto absolute = [](const std::string& p) {
    return p.empty() ? p : fs::absolute(p).lexically_normal().string();
  };
  info_.suite_name = suite.name;
  info_.suite_file = absolute(suite.file);
  for (const auto& e : suite.estimators) {
    info_.estimator_names.push_back(e.name);
    info_.estimator_types.push_back(e.type);
    const EstimatorTraits traits =
        estimatorRegistry().traits(ConfigMap(e.config, e.file, e.prefix));
    info_.estimator_real_time.push_back(traits.real_time);
    info_.estimator_costs.push_back(traits.relative_cost);
  }
  const std::vector<double> excitations = suite.excitations();
  for (std::size_t k = 0; k < suite.scenarios.size(); ++k) {
    const std::string& path = suite.scenarios[k];
    Scenario sc = k < suite.scenario_overrides.size()
                      ? Scenario::fromYamlFile(path, suite.scenario_overrides[k])
                      : Scenario::fromYamlFile(path);
    if (suite.duration_s) {
      sc.duration = *suite.duration_s;
      try {
        sc.validate();
      } catch (const std::invalid_argument& e) {
        throw InputError(suite.file, suite.lineOf("duration_s"), "duration_s",
                         "scenario " + path + ": " + e.what());
      }
    }
    sc.validate();
    if (suite.random_start_phase && sc.manoeuvre.type != ManoeuvreType::kSawtooth) {
      throw InputError(suite.file, suite.lineOf("random_start_phase"), "random_start_phase",
                       "scenario " + path + ": the manoeuvre '" + toString(sc.manoeuvre.type) +
                           "' has no sawtooth phase to randomise");
    }
    // Every excitation of the suite must be one the scenario's manoeuvre can run, or every
    // case at it would fail: refuse before any case runs.
    for (std::size_t i = 0; i < excitations.size(); ++i) {
      Scenario probe = sc;
      try {
        probe.setExcitation(excitations[i]);
      } catch (const std::invalid_argument& e) {
        // The appended reference is not on the sweep grid (Suite::excitations()).
        const std::string key = i == suite.sweep.size() ? "reference_excitation" : "sweep";
        throw InputError(suite.file, suite.lineOf(key), key,
                         "scenario " + path + " cannot run excitation " +
                             fmt::format("{}", excitations[i]) + ": " + e.what());
      }
    }
    const long long base =
        (suite.base_seed ? *suite.base_seed : static_cast<long long>(sc.seed)) + suite.seed_offset;
    info_.scenarios.push_back(scenarioInfo(sc, base));
    info_.scenarios.back().file = absolute(path);
    scenarios_.push_back(std::move(sc));
  }
  info_.excitations = suite.excitations();
  info_.sweep_size = static_cast<int>(suite.sweep.size());
  info_.reference_index = suite.referenceIndex();
  info_.seeds = suite.seeds;
  info_.band = suite.metrics.band;
  info_.rmse_skip_s = suite.metrics.rmse_skip_s;
  info_.required_fraction = suite.required_fraction;
  info_.trace_rate_hz = suite.trace_rate_hz;
  info_.estimator_bike = toString(suite.estimator_bike);
  info_.random_start_phase = suite.random_start_phase;
  info_.tyre_curves = tyreCurves(scenarios_.front(), info_.scenarios.front());
  std::set<std::string> inputs;
  if (!suite.file.empty()) inputs.insert(suite.file);
  for (std::size_t i = 0; i < scenarios_.size(); ++i) {
    const Scenario& sc = scenarios_[i];
    for (const std::string& f : {suite.scenarios[i], sc.bike_file, sc.front_tyre_file,
                                 sc.rear_tyre_file, sc.manoeuvre.torque_file}) {
      if (!f.empty()) inputs.insert(f);
    }
  }
  for (const auto& e : suite.estimators) {
    if (!e.file.empty()) inputs.insert(e.file);
    namedFiles(e.config, e.file, &inputs);
  }
  for (const auto& f : inputs) info_.input_hashes[absolute(f)] = fileHash(f);
}

SuiteRunner::~SuiteRunner() = default;

void SuiteRunner::precomputeTruths() {
  for (std::size_t s = 0; s < scenarios_.size(); ++s) {
    for (std::size_t x = 0; x < info_.excitations.size(); ++x) {
      const std::pair<int, int> key(static_cast<int>(s), static_cast<int>(x));
      Scenario sc = scenarios_[s];
      sc.setExcitation(info_.excitations[x]);
      // Simulated per seed in runTask: torque noise on a closed loop, or a phase per seed.
      if (!resamplingIsExact(sc) || suite_.random_start_phase) continue;
      try {
        cache_->truths[key] = std::make_shared<const SimulationResult>(simulateTruth(sc));
      } catch (const std::exception& e) {
        cache_->truth_errors[key] = e.what();
      }
    }
  }
}

void SuiteRunner::setEstimatorConfig(int index, const YAML::Node& config) {
  if (index < 0 || index >= static_cast<int>(suite_.estimators.size())) {
    throw std::out_of_range("SuiteRunner::setEstimatorConfig: no estimator " +
                            std::to_string(index));
  }
  suite_.estimators[index].config = config;
  cache_->group = -1;  // the logs stay valid; only the replays change
}

/// The group's log: resampled from the kept truth of its (scenario, excitation) when that is
/// exact, else simulated; a lift-off, an early stop or an empty log is the group's error.
/// Returns the wall time.
double SuiteRunner::simulateGroup(const CaseSpec& first) {
  const auto sim_t0 = Clock::now();
  cache_->group = first.group;
  cache_->sim.reset();
  cache_->windows.clear();
  cache_->error.clear();
  try {
    Scenario sc = caseScenario(first);
    const std::pair<int, int> key(first.scenario, first.excitation_index);
    // One truth for all seeds of a (scenario, excitation) unless the seed changes it.
    const bool shared = resamplingIsExact(sc) && !suite_.random_start_phase;
    if (shared && (cache_->truths.count(key) || cache_->truth_errors.count(key))) {
      if (!cache_->truths.count(key)) throw std::runtime_error(cache_->truth_errors.at(key));
      cache_->sim = std::make_shared<const SimulationResult>(
          resample(sc, *cache_->truths.at(key), static_cast<std::uint64_t>(first.seed)));
    } else if (shared) {
      if (cache_->truth_scenario != first.scenario ||
          cache_->truth_excitation != first.excitation_index) {
        cache_->truth.reset();
        cache_->truth_error.clear();
        cache_->truth_scenario = first.scenario;
        cache_->truth_excitation = first.excitation_index;
        try {
          cache_->truth = std::make_shared<const SimulationResult>(simulateTruth(sc));
        } catch (const std::exception& e) {
          cache_->truth_error = e.what();
        }
      }
      if (!cache_->truth) throw std::runtime_error(cache_->truth_error);
      cache_->sim = std::make_shared<const SimulationResult>(
          resample(sc, *cache_->truth, static_cast<std::uint64_t>(first.seed)));
    } else {
      cache_->sim = std::make_shared<const SimulationResult>(simulate(sc));
    }
    // A wheelie or stoppie (clamped or stopping the run) leaves the planar model the
    // estimators presume: the case fails with the event.
    const std::string lift_off = describeEvents(*cache_->sim);
    if (!lift_off.empty()) {
      cache_->error = "simulation: " + lift_off;
    } else if (cache_->sim->stopped_early) {
      cache_->error = "simulation stopped early";
    } else if (!cache_->sim->log.hasTruth() || cache_->sim->log.samples.empty()) {
      cache_->error = "simulation produced no samples with truth";
    }
  } catch (const std::exception& e) {
    cache_->error = std::string("simulation failed: ") + e.what();
  }
  return secondsSince(sim_t0);
}

Scenario SuiteRunner::caseScenario(const CaseSpec& c) const {
  Scenario sc = scenarios_[c.scenario];
  sc.setExcitation(c.excitation);
  sc.seed = static_cast<std::uint64_t>(c.seed);
  if (suite_.random_start_phase) {
    SawtoothOptions& saw = sc.manoeuvre.sawtooth;
    saw.start_delay = randomStartDelay(c.seed, saw.segment, sc.plant.step);
    saw.ramp_friction = RampFriction::kLowest;
  }
  return sc;
}

/// The information bounds (known tyre, tyre unknown): once per (scenario, excitation) on the
/// noise-free truth, or per group when the seed changes the truth. Returns the wall time (0
/// when kept).
double SuiteRunner::updateInformationBound(const CaseSpec& first) {
  const std::pair<int, int> truth_key(first.scenario, first.excitation_index);
  const SimulationResult* truth = suite_.random_start_phase ? nullptr
                                  : cache_->truths.count(truth_key)
                                      ? cache_->truths.at(truth_key).get()
                                  : cache_->truth && cache_->truth_scenario == first.scenario &&
                                          cache_->truth_excitation == first.excitation_index
                                      ? cache_->truth.get()
                                      : nullptr;
  const bool by_truth = truth != nullptr;
  const bool fresh =
      by_truth ? (cache_->info_scenario == first.scenario &&
                  cache_->info_excitation == first.excitation_index && cache_->info_group == -1)
               : cache_->info_group == first.group;
  if (!fresh) {
    const auto info_t0 = Clock::now();
    const Scenario& sc = scenarios_[first.scenario];
    InformationOptions iopt;
    iopt.band = suite_.metrics.band;
    const std::vector<double>& steps = info_.scenarios[first.scenario].step_times;
    const MeasurementLog& log = by_truth ? truth->log : cache_->sim->log;
    const FrictionModel model = informationModel(sc);
    const StiffnessTruth stiffness = informationStiffness(sc);
    try {
      cache_->info_delays =
          informationDelays(model, log, steps, informationNoise(sc), iopt, stiffness);
    } catch (const std::exception&) {
      cache_->info_delays.assign(steps.size(), std::nullopt);
    }
    try {
      cache_->info_delays_unknown_tyre =
          informationDelaysUnknownTyre(model, log, steps, informationNoise(sc), iopt, stiffness)
              .delay_s;
    } catch (const std::exception&) {
      cache_->info_delays_unknown_tyre.assign(steps.size(), std::nullopt);
    }
    cache_->info_scenario = first.scenario;
    cache_->info_excitation = first.excitation_index;
    cache_->info_group = by_truth ? -1 : first.group;
    return secondsSince(info_t0);
  }
  return 0.0;
}

/// A fused estimator on a road with water: the wetness sensor simulated alongside the run
/// (same speed trace and water heights), its classifier's windows (kept per classifier file for
/// the group).
const std::vector<wetness::WetnessEstimate>* SuiteRunner::wetnessWindows(
    const fusion::FusedEstimator& fused, const CaseSpec& first, const std::vector<double>& t) {
  auto it = cache_->windows.find(fused.options().classifier);
  if (it == cache_->windows.end()) {
    const MeasurementLog& log = cache_->sim->log;
    const std::size_t n = log.samples.size();
    std::vector<double> speed(n);
    for (std::size_t i = 0; i < n; ++i) speed[i] = log.truth[i].vx;
    // The sensor's noise seed differs from the vehicle's (same case seed).
    const std::uint64_t seed = static_cast<std::uint64_t>(first.seed) * 7919u + 17u;
    it = cache_->windows
             .emplace(fused.options().classifier, classifyRun(scenarios_[first.scenario].surface, t,
                                                              speed, fused.classifierModel(), seed))
             .first;
  }
  return &it->second;
}

/// One case on the group's log: the estimator built from its config, every sample replayed
/// (update timing, iterations, statuses), the run metrics with the information delays, and the
/// trace when asked for. An estimator that throws leaves `r` not ok with the message.
void SuiteRunner::replayCase(const CaseSpec& c, const CaseSpec& first, CaseResult& r) {
  const ScenarioInfo& si = info_.scenarios[first.scenario];
  MetricOptions mopt = suite_.metrics;
  const SimulationResult& sim = *cache_->sim;
  const MeasurementLog& log = sim.log;
  const std::size_t n = log.samples.size();
  std::vector<double> t(n), mu_true(n), mu_hat(n), sigma(n);
  std::vector<Estimate> stiffness_trace;  // k columns of the trace (traced cases only)
  Estimate last_estimate;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = log.samples[i].t;
    mu_true[i] = log.truth[i].mu_max;
  }
  for (const auto& seg : sim.segments) {
    if (seg.complete) r.achieved_excitation.push_back(seg.excitation_log);
  }
  try {
    const EstimatorSpec& spec = suite_.estimators[c.estimator];
    BuildContext context;
    if (suite_.estimator_bike == EstimatorBike::kScenario) {
      context.bike_file = scenarios_[first.scenario].bike_file;
    }
    std::unique_ptr<Estimator> est =
        estimatorRegistry().build(ConfigMap(spec.config, spec.file, spec.prefix), context);
    // A fused estimator on a road with water: the classifier's windows fed in time order.
    auto* fused = dynamic_cast<fusion::FusedEstimator*>(est.get());
    const std::vector<wetness::WetnessEstimate>* windows = nullptr;
    if (fused && !scenarios_[first.scenario].surface.empty()) {
      windows = wetnessWindows(*fused, first, t);
    }
    std::size_t next_window = 0;
    auto last_cancel_check = Clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      const auto t0 = Clock::now();
      if (windows) {
        while (next_window < windows->size() && (*windows)[next_window].t <= t[i]) {
          fused->observe((*windows)[next_window++]);
        }
      }
      const Estimate e = est->update(log.samples[i]);
      const auto t1 = Clock::now();
      const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      // Outside the timed update; the clock is read anyway.
      if (cancelled_ && t1 - last_cancel_check >= std::chrono::milliseconds(kCancelPollMs)) {
        last_cancel_check = t1;
        if (cancelled_()) throw RunCancelled();
      }
      mu_hat[i] = e.mu_max;
      sigma[i] = e.mu_sigma;
      if (c.trace && e.stiffness_count > 0) {
        if (stiffness_trace.empty()) stiffness_trace.resize(n);
        stiffness_trace[i] = e;
      }
      if (i + 1 == n) last_estimate = e;
      r.update_us.add(us);
      r.compute_s += us * 1e-6;
      if (e.iterations > 0) {
        r.iterations.add(e.iterations);
        r.solve_us.add(us);
      }
      ++r.statuses[toString(e.status)];
    }
  } catch (const RunCancelled&) {
    throw;  // the run stops; not a failed estimator
  } catch (const std::exception& e) {
    r.message = std::string("estimator failed: ") + e.what();
    return;
  }
  r.ok = true;
  // The stiffness estimate at the end of the run against the plant tyres' LKX.
  const Scenario& scn = scenarios_[first.scenario];
  r.stiffness.count = last_estimate.stiffness_count;
  r.stiffness.learned = last_estimate.stiffness_learned;
  for (int w = 0; w < 2; ++w) {
    const int src = last_estimate.stiffness_count == 2 ? w : 0;
    if (last_estimate.stiffness_count > 0) {
      r.stiffness.k[w] = last_estimate.stiffness[src];
      r.stiffness.sigma[w] = last_estimate.stiffness_sigma[src];
    }
    r.stiffness.plant_lkx[w] = plantLkx(scn, w, n > 0 ? t.back() : 0.0);
  }
  r.simulated_s = n > 1 ? t.back() - t.front() : 0.0;
  r.metrics = computeRunMetrics(t, mu_true, mu_hat, si.step_times, mopt);
  for (WindowMetrics& w : r.metrics.windows) {
    if (w.index >= 1 && w.index <= static_cast<int>(cache_->info_delays.size())) {
      w.info_delay_s = cache_->info_delays[w.index - 1];
    }
    if (w.index >= 1 && w.index <= static_cast<int>(cache_->info_delays_unknown_tyre.size())) {
      w.info_delay_unknown_tyre_s = cache_->info_delays_unknown_tyre[w.index - 1];
    }
  }
  if (c.trace) {
    r.trace =
        decimatedTrace(sim, scn, t, mu_true, mu_hat, sigma, stiffness_trace, info_.trace_rate_hz);
  }
}

std::vector<CaseResult> SuiteRunner::runTask(const std::vector<CaseSpec>& cases) {
  std::vector<CaseResult> out;
  if (cases.empty()) return out;
  const CaseSpec& first = cases.front();
  // One simulation per group, kept for the next task of the same group.
  double simulation_s = 0.0;
  if (cache_->group != first.group) simulation_s = simulateGroup(first);
  if (cache_->error.empty() && cache_->sim) simulation_s += updateInformationBound(first);
  for (const CaseSpec& c : cases) {
    if (cancelled_ && cancelled_()) throw RunCancelled();
    const auto replay_t0 = Clock::now();
    CaseResult r;
    r.id = c.id;
    r.estimator = info_.estimator_names[c.estimator];
    r.simulation_s = simulation_s;
    simulation_s = 0.0;  // attributed to the first case of the task
    if (!cache_->error.empty()) {
      r.message = cache_->error;
      out.push_back(std::move(r));
      continue;
    }
    replayCase(c, first, r);
    if (r.ok) r.replay_s = secondsSince(replay_t0);
    out.push_back(std::move(r));
  }
  return out;
}

double estimatorCostWeight(const std::string& type) {
  return type.rfind("mhe", 0) == 0 ? 50.0 : 1.0;
}

double estimatorCostWeight(const RunInfo& info, int estimator) {
  if (estimator >= 0 && estimator < static_cast<int>(info.estimator_costs.size())) {
    return info.estimator_costs[estimator];
  }
  return estimatorCostWeight(info.estimator_types[estimator]);
}

std::vector<Task> makeTasks(const RunInfo& info, const std::vector<CaseSpec>& cases) {
  // Per group: one task per heavy estimator; the light ones join the group's first task (so a
  // group with one MHE is simulated once), or form a task of their own if there is no heavy one.
  std::vector<Task> tasks;
  std::map<int, std::vector<std::size_t>> heavy_tasks;  // group -> indices into tasks
  std::map<int, std::vector<const CaseSpec*>> light;
  std::vector<int> order;
  for (const CaseSpec& c : cases) {
    if (!heavy_tasks.count(c.group) && !light.count(c.group)) order.push_back(c.group);
    const double w = estimatorCostWeight(info, c.estimator);
    if (w > 1.0) {
      heavy_tasks[c.group].push_back(tasks.size());
      tasks.push_back({{c.id}, w * info.scenarios[c.scenario].duration_s});
    } else {
      light[c.group].push_back(&c);
    }
  }
  for (int g : order) {
    if (!light.count(g)) continue;
    Task* target = nullptr;
    if (heavy_tasks.count(g)) {
      target = &tasks[heavy_tasks[g].front()];
    } else {
      tasks.push_back({});
      target = &tasks.back();
    }
    for (const CaseSpec* c : light[g]) {
      target->case_ids.push_back(c->id);
      target->cost +=
          estimatorCostWeight(info, c->estimator) * info.scenarios[c->scenario].duration_s;
    }
    std::sort(target->case_ids.begin(), target->case_ids.end());
  }
  return tasks;
}

ProgressFunction stderrProgressBar() {
  const auto t0 = Clock::now();
  return [t0](int done, int total) {
    const double el = secondsSince(t0);
    const int width = 30;
    const int filled = total > 0 ? width * done / total : width;
    std::string bar(filled, '#');
    bar += std::string(width - filled, '.');
    auto mmss = [](double s) {
      const int v = static_cast<int>(std::lround(s));
      return fmt::format("{}:{:02d}", v / 60, v % 60);
    };
    std::string eta = done > 0 && done < total ? ", ETA " + mmss(el * (total - done) / done) : "";
    std::cerr << fmt::format("\r[{}] {}/{} cases, {} elapsed{}   ", bar, done, total, mmss(el), eta)
              << (done == total ? "\n" : "") << std::flush;
  };
}

RunOutput runSuite(const Suite& suite, const RunOptions& options) {
  if (options.shard_n < 1 || options.shard_k < 1 || options.shard_k > options.shard_n) {
    throw InputError("", 0, "shard", "expected K/N with 1 <= K <= N");
  }
  const auto t0 = Clock::now();
  if (options.figures) figureExtension(options.figure_format);  // bad format: before any case
  suite.validateEstimators();
  SuiteRunner runner(suite);
  // The output directory is checked (and an earlier run's report cleared) before any case runs.
  const OutputDirectoryLock lock = prepareOutputDirectory(
      options.out_dir, options.shard_n == 1 ? StaleShards::kRemoveAll : StaleShards::kKeep,
      options.shard_n == 1 ? DirectoryLock::kExclusive : DirectoryLock::kShared);
  const fs::path dir(options.out_dir);
  // Shard files of an earlier run with another shard count would be merged by mistake:
  // remove them (shards K/N of this N, written by other array jobs, are kept).
  const std::string suffix = "-of-" + std::to_string(options.shard_n) + ".jsonl";
  for (const auto& entry : fs::directory_iterator(dir / "cases")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".jsonl") continue;
    if (name.size() < suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      fs::remove(entry.path());
    }
  }
  RunOutput out;
  out.info = runner.info();
  const std::vector<CaseSpec> all = enumerateCases(out.info);
  std::vector<CaseSpec> mine;
  std::vector<int> ids;
  for (const auto& c : all) {
    if (inShard(c, options.shard_k, options.shard_n)) {
      mine.push_back(c);
      ids.push_back(c.id);
    }
  }
  std::vector<Task> tasks = makeTasks(out.info, mine);
  ProgressFunction progress;
  if (options.progress) progress = stderrProgressBar();
  // In process the replay loops ask as well; a worker never calls the caller's function.
  if (options.jobs <= 0) runner.setCancel(options.cancelled);
  out.results = runTasks(
      all, tasks, [&](const std::vector<CaseSpec>& c) { return runner.runTask(c); }, options.jobs,
      progress, options.cancelled);
  if (options.cancelled && options.cancelled()) throw RunCancelled();  // before any output
  for (auto& r : out.results) {
    if (r.estimator.empty()) r.estimator = out.info.estimator_names[all[r.id].estimator];
  }
  out.wall_time_s = secondsSince(t0);
  fs::create_directories(dir / "cases");
  out.shard_file = (dir / "cases" / shardFileName(options.shard_k, options.shard_n)).string();
  writeShardFile(out.shard_file, out.info, options.shard_k, options.shard_n, ids, out.results,
                 out.wall_time_s);
  if (options.shard_n == 1) {
    out.summary = buildSummary(out.info, out.results, out.wall_time_s, options.jobs);
    out.warnings = writeReport(options.out_dir, out.info, out.results, out.summary, options.figures,
                               options.figure_format);
  }
  return out;
}

RunOutput mergeShards(const std::vector<std::string>& inputs, const std::string& out_dir,
                      bool figures, const std::string& figure_format) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    const fs::path p(in);
    if (isDirectory(p / "cases")) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p / "cases")) {
        if (e.path().extension() == ".jsonl") found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw InputError(in, 0, "", "no shard files in " + (p / "cases").string());
      files.insert(files.end(), found.begin(), found.end());
    } else if (isRegularFile(p)) {
      files.push_back(p.string());
    } else {
      throw InputError(in, 0, "", "neither a run directory (with cases/) nor a shard file");
    }
  }
  if (files.empty()) throw InputError("", 0, "", "nothing to merge");
  RunOutput out;
  std::map<int, std::string> owner;
  std::string reference;
  std::set<std::pair<int, int>> shards;
  int n_of = 0;
  for (const auto& f : files) {
    ShardFile s = readShardFile(f);
    if (!reference.empty() && s.info.input_hashes != out.info.input_hashes) {
      // Name the first input whose content differs (or that only one shard has).
      std::string which = "the set of input files differs";
      for (const auto& [path, hash] : s.info.input_hashes) {
        const auto it = out.info.input_hashes.find(path);
        if (it == out.info.input_hashes.end()) {
          which = path + " is an input of this shard only";
          break;
        }
        if (it->second != hash) {
          which = path + " changed (hash " + hash + " here, " + it->second + " in " +
                  files.front() + ")";
          break;
        }
      }
      throw InputError(f, 1, "run.input_hashes",
                       "shard made from other inputs than " + files.front() + ": " + which);
    }
    const std::string fp = s.info.toJson().dump();
    if (reference.empty()) {
      reference = fp;
      out.info = s.info;
      n_of = s.n;
    } else if (fp != reference) {
      throw InputError(f, 1, "run", "shard of a different suite or settings than " + files.front());
    }
    if (!shards.insert({s.k, s.n}).second) {
      throw InputError(f, 1, "shard", fmt::format("shard {}/{} given twice", s.k, s.n));
    }
    for (auto& r : s.results) {
      auto [it, fresh] = owner.emplace(r.id, f);
      if (!fresh) {
        throw InputError(f, 0, "", fmt::format("case {} is also in {}", r.id, it->second));
      }
      out.results.push_back(std::move(r));
    }
    out.wall_time_s += s.wall_time_s;
  }
  const int total = out.info.caseCount();
  if (static_cast<int>(out.results.size()) != total) {
    std::string missing;
    if (n_of > 0) {
      for (int k = 1; k <= n_of; ++k) {
        if (!shards.count({k, n_of})) missing += fmt::format(" {}/{}", k, n_of);
      }
    }
    throw InputError(files.front(), 0, "",
                     fmt::format("the shards hold {} of {} cases{}", out.results.size(), total,
                                 missing.empty() ? "" : " (missing shards:" + missing + ")"));
  }
  std::sort(out.results.begin(), out.results.end(),
            [](const CaseResult& a, const CaseResult& b) { return a.id < b.id; });
  out.summary = buildSummary(out.info, out.results, out.wall_time_s, 0);
  const OutputDirectoryLock lock = prepareOutputDirectory(out_dir, StaleShards::kKeep);
  out.warnings = writeReport(out_dir, out.info, out.results, out.summary, figures, figure_format);
  return out;
}

}  // namespace motomu::harness
