/// @file micro_mhe.cpp
/// Google-Benchmark micro benchmark of the moving-horizon estimator: one MHE update (the
/// update that closes an interval and solves the window with Ipopt) for N in {5 (shipped), 10,
/// 20} at the shipped 25 Hz node rate (0.2, 0.4, 0.8 s windows), with the shipped
/// benchmarks/estimators/mhe.yaml (budget included) on a stream of
/// paper_sawtooth samples (e = 0.8, replayed with continuing time stamps, so every phase -
/// drive, brake, coasting, friction steps - is in the mix). The benchmark time is the wall time
/// of the solving updates only (manual timing); the counters give the distribution over the
/// run (median, p90, p99, max of the wall time; median and p99 of the thread CPU time, which
/// excludes descheduling on a loaded machine), Ipopt iterations per solve, the share of a solve
/// spent in the NLP evaluations (model + AD + Hessian assembly), the cost of the cheap updates
/// between nodes, and the real-time figure: the sum of update_us over all updates per simulated
/// second. Goal: median <= 2 ms, p99 <= 10 ms at N >= 20; <= 0.2 s per simulated second.
/// BM_MheStiffnessUpdate: N = 5 with the slip stiffness estimated (goal: median <= 1.3x fixed).
/// The second argument is the window solver, all in one run: 0 Ipopt (shipped), 1 Ceres
/// (`solver: ceres`, same options otherwise: the MHE's Ceres defaults, TinySolver with the
/// step-size stop 1e-6), 2 Ceres' trust-region path (`ceres: {minimizer: trust-region,
/// parameter_tolerance: 1e-8}`, sparse Cholesky), 3 TinySolver at Ceres' own step-size stop
/// (`ceres: {parameter_tolerance: 1e-8}`); the label says which.
#include <benchmark/benchmark.h>
#include <time.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/statistics.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/mhe/mhe.hpp"
#include "sawtooth_stream.hpp"

namespace {

/// The shipped mhe.yaml with `horizon` = n, the slip stiffness fixed or estimated and, with
/// `errors`, every sensor and road error estimated (window parameters).
std::unique_ptr<motomu::mhe::MheEstimator> shipped(int n, motomu::StiffnessMode stiffness,
                                                   bool errors, int backend) {
  const std::string file = motomu::dataPath("benchmarks/estimators/mhe.yaml");
  YAML::Node root = motomu::loadYamlFile(file);
  root["options"]["horizon"] = n;
  root["options"]["solver"] = backend == 0 ? "ipopt" : "ceres";
  if (backend == 2) root["options"]["ceres"]["minimizer"] = "trust-region";
  if (backend >= 2) root["options"]["ceres"]["parameter_tolerance"] = 1e-8;
  root["options"]["slip_stiffness"]["mode"] =
      stiffness == motomu::StiffnessMode::kEstimate ? "estimate" : "fixed";
  if (errors) {
    for (const char* key : {"ax_offset", "grade", "radius_scale", "torque_scale"})
      root["options"][key]["mode"] = "estimate";
  }
  const motomu::ConfigMap config(root, file);
  const motomu::EstimatorModel model = motomu::EstimatorModel::fromConfig(config.map("model"));
  const motomu::ConfigMap options = config.map("options");
  auto est = std::make_unique<motomu::mhe::MheEstimator>(
      model, motomu::mhe::MheOptions::fromConfig(options));
  options.finish();
  return est;
}

/// CPU time of this thread, microseconds (excludes the time the scheduler gives to others, so
/// it separates the estimator's own cost from the load of the machine).
double threadCpuMicroseconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

/// A quantile of the timings (motomu::quantile, linear between order statistics); 0 if none.
double quantileOf(const std::vector<double>& v, double q) {
  return motomu::quantile(v, q).value_or(0.0);
}

void mheUpdate(benchmark::State& state, motomu::StiffnessMode stiffness, bool errors = false) {
  const int n = static_cast<int>(state.range(0));
  const int backend = static_cast<int>(state.range(1));
  state.SetLabel(backend == 0   ? "ipopt"
                 : backend == 1 ? "ceres"
                 : backend == 2 ? "ceres-trust-region"
                                : "ceres-tiny-ptol-1e-8");
  auto est = shipped(n, stiffness, errors, backend);
  motomu::micro::LoopedStream stream;
  auto next = [&stream]() { return stream.next(); };
  // Warm-up: 1 s, the window is full and in steady state.
  for (int i = 0; i < 1000; ++i) est->update(next());
  const motomu::mhe::MheStatistics before = est->statistics();
  std::vector<double> solve_us, solve_cpu_us, cheap_us;
  double total_us = 0.0, t_first = -1.0, t_last = 0.0;
  long iterations = 0;
  for (auto _ : state) {
    // Cheap updates up to the next node, then the solving update (the one timed).
    for (;;) {
      const motomu::Sample s = next();
      const double cpu0 = threadCpuMicroseconds();
      const motomu::Estimate e = est->update(s);
      const double cpu = threadCpuMicroseconds() - cpu0;
      benchmark::DoNotOptimize(e.mu_max);
      total_us += e.update_us;
      if (t_first < 0.0) t_first = s.t;
      t_last = s.t;
      const bool solved =
          est->statistics().solves > before.solves + static_cast<long>(solve_us.size());
      if (solved) {
        solve_us.push_back(e.update_us);
        solve_cpu_us.push_back(cpu);
        iterations += e.iterations;
        state.SetIterationTime(1e-6 * e.update_us);
        break;
      }
      cheap_us.push_back(e.update_us);
    }
  }
  const motomu::mhe::MheStatistics& after = est->statistics();
  const double solves = static_cast<double>(solve_us.size());
  state.counters["median_us"] = quantileOf(solve_us, 0.5);
  state.counters["p90_us"] = quantileOf(solve_us, 0.9);
  state.counters["p99_us"] = quantileOf(solve_us, 0.99);
  state.counters["max_us"] = quantileOf(solve_us, 1.0);
  state.counters["cpu_median_us"] = quantileOf(solve_cpu_us, 0.5);
  state.counters["cpu_p99_us"] = quantileOf(solve_cpu_us, 0.99);
  state.counters["iter_mean"] = static_cast<double>(iterations) / std::max(1.0, solves);
  state.counters["eval_share"] =
      (after.eval_us - before.eval_us) / std::max(1e-9, after.solve_us - before.solve_us);
  state.counters["between_us"] = quantileOf(cheap_us, 0.5);
  state.counters["timeouts"] = static_cast<double>(after.timeouts - before.timeouts);
  state.counters["failures"] = static_cast<double>(after.failures - before.failures);
  state.counters["s_per_sim_s"] = 1e-6 * total_us / std::max(1e-9, t_last - t_first);
}

void BM_MheUpdate(benchmark::State& state) { mheUpdate(state, motomu::StiffnessMode::kFixed); }
/// The same with one slip stiffness scale estimated (a window parameter, frozen outside the
/// linear region).
void BM_MheStiffnessUpdate(benchmark::State& state) {
  mheUpdate(state, motomu::StiffnessMode::kEstimate);
}

/// The same with the five sensor and road errors estimated (window parameters).
void BM_MheErrorParametersUpdate(benchmark::State& state) {
  mheUpdate(state, motomu::StiffnessMode::kFixed, true);
}

// 2400 solves = 96 s of 25 Hz MHE nodes: the 24 s stream four times per run.
BENCHMARK(BM_MheUpdate)
    ->ArgsProduct({{5, 10, 20}, {0, 1, 2, 3}})
    ->UseManualTime()
    ->Iterations(2400)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MheStiffnessUpdate)
    ->ArgsProduct({{5}, {0, 1, 2}})
    ->UseManualTime()
    ->Iterations(2400)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_MheErrorParametersUpdate)
    ->ArgsProduct({{5}, {0, 1, 2}})
    ->UseManualTime()
    ->Iterations(2400)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
