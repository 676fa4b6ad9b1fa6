/// @file micro_replay.cpp
/// Google-Benchmark: `motomu estimate`'s replay loop without its file I/O: one whole 96 s
/// paper_sawtooth log at 1 kHz (seed 1, e = 0.8) through a fresh shipped estimator, each
/// estimate stored in preallocated columns (as the Python binding's Estimator.run does).
/// The reference of python/bench/time_estimator_run.py (docs/python.md).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

const std::vector<motomu::Sample>& paperLog() {
  static const std::vector<motomu::Sample> s = [] {
    motomu::Scenario sc = motomu::Scenario::fromYamlFile(
        motomu::dataPath("benchmarks/scenarios/paper_sawtooth.yaml"));
    sc.seed = 1;
    return motomu::simulate(sc).log.samples;
  }();
  return s;
}

void replay(benchmark::State& state, const std::string& name) {
  const std::vector<motomu::Sample>& log = paperLog();
  const std::size_t n = log.size();
  std::vector<double> mu(n), sigma(n), us(n);
  for (auto _ : state) {
    state.PauseTiming();
    auto estimator = motomu::estimatorRegistry().buildFromFile(motomu::estimatorConfigPath(name));
    state.ResumeTiming();
    for (std::size_t i = 0; i < n; ++i) {
      const motomu::Estimate e = estimator->update(log[i]);
      mu[i] = e.mu_max;
      sigma[i] = e.mu_sigma;
      us[i] = e.update_us;
    }
    benchmark::DoNotOptimize(mu.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long long>(n));
}

void BM_ReplayPaperLogEkfPaper(benchmark::State& state) { replay(state, "ekf-paper"); }
void BM_ReplayPaperLogEkf(benchmark::State& state) { replay(state, "ekf"); }

}  // namespace

BENCHMARK(BM_ReplayPaperLogEkfPaper)->Unit(benchmark::kMillisecond)->Repetitions(7);
BENCHMARK(BM_ReplayPaperLogEkf)->Unit(benchmark::kMillisecond)->Repetitions(7);

BENCHMARK_MAIN();
