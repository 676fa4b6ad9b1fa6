/// @file micro_wetness.cpp
/// Google-Benchmark micro benchmarks of the wetness sensor: the analysis (streaming classifier:
/// segment FFTs, band power, statuses, decision) and the Welch PSD of a seeded 50 kHz signal, and
/// the signal simulator. `x_real_time` = seconds of signal per CPU second (goal: >= 200).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/signal_model.hpp"
#include "motomu/wetness/spectrum.hpp"

namespace {
namespace mw = motomu::wetness;

/// 4 s at 80 km/h in 4th gear: 2 s dry, 2 s at 1 mm (fender, seed 1).
const std::vector<double>& signal() {
  static const std::vector<double> x = [] {
    const std::string data = motomu::dataPath("data/wetness/");
    mw::Track t;
    t.segments = {{2.0, 0.0, 80 / 3.6, 80 / 3.6, 4}, {2.0, 1.0, 80 / 3.6, 80 / 3.6, 4}};
    mw::SignalSimulator sim(t, mw::loadSensorParameters(data + "sensor.yaml"),
                            mw::loadPowertrain(data + "sport_tourer_powertrain.yaml"),
                            mw::Mount::kFender, 1);
    std::vector<double> s(sim.totalSamples());
    sim.generate(s.data(), s.size());
    return s;
  }();
  return x;
}

void setRealTime(benchmark::State& state, std::size_t samples_per_iteration) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples_per_iteration));
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * samples_per_iteration / 50000.0,
                         benchmark::Counter::kIsRate);
}

void BM_WetnessClassify(benchmark::State& state) {
  const auto& x = signal();
  const mw::WetnessModel model =
      mw::WetnessModel::fromYamlFile(motomu::dataPath("data/wetness/fender.yaml"));
  const auto block = static_cast<std::size_t>(state.range(0));
  std::vector<mw::WetnessEstimate> out;
  out.reserve(256);
  for (auto _ : state) {
    mw::StreamingClassifier c(model, 50000);
    for (std::size_t i = 0; i + block <= x.size(); i += block) {
      out.clear();
      c.push(x.data() + i, block, 80 / 3.6, out);
      benchmark::DoNotOptimize(out.data());
    }
  }
  setRealTime(state, x.size() / block * block);
}
BENCHMARK(BM_WetnessClassify)->Arg(1024)->Arg(8192);

void BM_WetnessWelchPsd(benchmark::State& state) {
  const auto& x = signal();
  mw::SegmentOptions o;
  o.segment = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    mw::WelchPsd w(o, 50000);
    w.push(x.data(), x.size());
    benchmark::DoNotOptimize(w.density());
  }
  setRealTime(state, x.size());
}
BENCHMARK(BM_WetnessWelchPsd)->Arg(512)->Arg(4096);

void BM_WetnessSimulate(benchmark::State& state) {
  const std::string data = motomu::dataPath("data/wetness/");
  const auto sensor = mw::loadSensorParameters(data + "sensor.yaml");
  const auto power = mw::loadPowertrain(data + "sport_tourer_powertrain.yaml");
  mw::Track t;
  t.segments = {{1.0, state.range(0) / 10.0, 80 / 3.6, 80 / 3.6, 4}};
  std::vector<double> s(50000);
  for (auto _ : state) {
    mw::SignalSimulator sim(t, sensor, power, mw::Mount::kFender, 1);
    sim.generate(s.data(), s.size());
    benchmark::DoNotOptimize(s.data());
  }
  setRealTime(state, s.size());
}
BENCHMARK(BM_WetnessSimulate)->Arg(0)->Arg(10);  // dry, 1 mm

}  // namespace

BENCHMARK_MAIN();
