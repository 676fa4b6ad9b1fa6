/// @file micro_fusion.cpp
/// Google-Benchmark micro benchmark: the cost fusion adds to an EKF update. The joint EKF
/// alone and wrapped (`ekf-fused`) on the same looped sawtooth stream; the fused one also
/// observes a classifier window every 25 samples (40 Hz at 1 kHz), alternating dry and wet
/// every 2 s so that informs happen. Goal: fused - plain <= 0.2 us per update. Also the
/// observe() of one window and one inform() of the EKF alone.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/wrappers/fused_estimator.hpp"
#include "sawtooth_stream.hpp"

namespace {

std::unique_ptr<motomu::Estimator> build(const std::string& name) {
  return motomu::estimatorRegistry().buildFromFile(motomu::estimatorConfigPath(name));
}

void BM_EkfUpdatePlain(benchmark::State& state) {
  auto est = build("ekf");
  motomu::micro::LoopedStream stream;
  for (auto _ : state) benchmark::DoNotOptimize(est->update(stream.next()));
  state.SetItemsProcessed(state.iterations());
}

void BM_EkfUpdateFused(benchmark::State& state) {
  auto est = build("ekf-fused");
  auto* fused = dynamic_cast<motomu::fusion::FusedEstimator*>(est.get());
  motomu::micro::LoopedStream stream;
  long k = 0;
  for (auto _ : state) {
    const motomu::Sample s = stream.next();
    if (k % 25 == 0) {
      const bool wet = (k / 2000) % 2 == 1;
      fused->observe(s.t, wet ? 2 : 0, 0.99);
    }
    ++k;
    benchmark::DoNotOptimize(est->update(s));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["informs"] = static_cast<double>(fused->informs());
}

void BM_FusionObserveWindow(benchmark::State& state) {
  auto est = build("ekf-fused");
  auto* fused = dynamic_cast<motomu::fusion::FusedEstimator*>(est.get());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.025;
    benchmark::DoNotOptimize(fused->observe(t, 0, 0.99));  // steady condition: no inform
  }
}

void BM_EkfInform(benchmark::State& state) {
  auto est = build("ekf");
  motomu::micro::LoopedStream stream;
  for (int i = 0; i < 1000; ++i) est->update(stream.next());
  for (auto _ : state) est->inform(1.0, 0.8, 0.2);
}

}  // namespace

BENCHMARK(BM_EkfUpdatePlain);
BENCHMARK(BM_EkfUpdateFused);
BENCHMARK(BM_FusionObserveWindow);
BENCHMARK(BM_EkfInform);
BENCHMARK_MAIN();
