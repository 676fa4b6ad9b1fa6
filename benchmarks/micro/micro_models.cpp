/// @file micro_models.cpp
/// Google-Benchmark micro benchmarks of the models: the full Magic Formula F_x0 (double), the
/// simplified MF with exact derivatives (AutoDiffScalar: dF_x/dkappa, dF_x/dF_z,
/// dF_x/dmu_max), one plant RK4 step (load loop included), a whole paper_sawtooth simulate()
/// (96 s, shooting included), simulateTruth() and the per-seed resample() that replaces
/// simulate() for every further seed; the engine-order canceller per sample (known ratio, four
/// orders) and one ratio search over a second of data.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/simulation/plant.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/wrappers/vibration_canceller.hpp"

namespace {

const motomu::MfTyre& rearTyre() {
  static const motomu::MfTyre t =
      motomu::MfTyre::fromFile(motomu::dataPath("data/tyres/rear_180_55_ZR17.tir"));
  return t;
}

/// 64 slips from a locked wheel to a spinning one and loads around the static rear load, so
/// the branches (sgn kappa_x, E per sign) are all in the mix.
struct Inputs {
  std::vector<double> kappa, fz;
  Inputs() {
    for (int i = 0; i < 64; ++i) {
      kappa.push_back(-1.0 + 1.9 * i / 63.0);
      fz.push_back(900.0 + 25.0 * i);
    }
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_FullMfFx(benchmark::State& state) {
  const motomu::MfTyre& t = rearTyre();
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r =
        motomu::pureLongitudinalForce<double>(t, in.fz[i & 63], in.kappa[i & 63], 0.0, 20.0, 0.0);
    benchmark::DoNotOptimize(r.fx);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullMfFx);

void BM_SimplifiedMfFx(benchmark::State& state) {
  const motomu::SimplifiedMf s = motomu::SimplifiedMf::fromTyre(rearTyre());
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.fx(in.fz[i & 63], in.kappa[i & 63], 1.1));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimplifiedMfFx);

/// F_x and its gradient w.r.t. (kappa, F_z, mu_max) in one evaluation (what an EKF/MHE needs).
void BM_SimplifiedMfWithDerivatives(benchmark::State& state) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const motomu::SimplifiedMf s = motomu::SimplifiedMf::fromTyre(rearTyre());
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const Ad k(in.kappa[i & 63], 3, 0), f(in.fz[i & 63], 3, 1), m(1.1, 3, 2);
    const Ad fx = s.fx(f, k, m);
    benchmark::DoNotOptimize(fx.value());
    benchmark::DoNotOptimize(fx.derivatives().data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimplifiedMfWithDerivatives);

/// Full MF with exact dF_x/dkappa, dF_x/dF_z.
void BM_FullMfWithDerivatives(benchmark::State& state) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  const motomu::MfTyre& t = rearTyre();
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const Ad k(in.kappa[i & 63], 2, 0), f(in.fz[i & 63], 2, 1), g(0.0), v(20.0);
    const auto r = motomu::pureLongitudinalForce<Ad>(t, f, k, g, v, 0.0);
    benchmark::DoNotOptimize(r.fx.derivatives().data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullMfWithDerivatives);

/// One plant step h = 1 ms (4 RK4 stages, each solving the load loop) under a drive torque at
/// 20 m/s; the state is reset every 1000 steps so the speed stays in the band of the paper run.
void BM_PlantRk4Step(benchmark::State& state) {
  const motomu::Scenario sc = motomu::Scenario::defaults();
  motomu::Plant plant(sc.bike, sc.front_tyre, sc.rear_tyre);
  plant.reset(20.0);
  const double torque_rear = static_cast<double>(state.range(0));
  const double torque_front = -static_cast<double>(state.range(1));
  long substeps = 0, steps = 0;
  for (auto _ : state) {
    if (plant.stepIndex() == 1000) {
      state.PauseTiming();
      plant.reset(20.0);
      state.ResumeTiming();
    }
    substeps += plant.advance(torque_front, torque_rear).substeps;
    ++steps;
  }
  state.counters["substeps/step"] = static_cast<double>(substeps) / static_cast<double>(steps);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantRk4Step)->Args({0, 0})->Args({300, 0})->Args({0, 400});

motomu::Scenario paperScenario() {
  return motomu::Scenario::fromYamlFile(
      motomu::dataPath("benchmarks/scenarios/paper_sawtooth.yaml"));
}

/// The whole 96 s paper_sawtooth run at e = 0.8 (96 000 plant steps plus the shooting).
void BM_SimulatePaperSawtooth(benchmark::State& state) {
  const motomu::Scenario sc = paperScenario();
  for (auto _ : state) {
    const motomu::SimulationResult r = motomu::simulate(sc);
    benchmark::DoNotOptimize(r.log.samples.data());
    state.counters["plant_steps"] = static_cast<double>(r.plant_steps);
  }
}
BENCHMARK(BM_SimulatePaperSawtooth)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SimulateTruthPaperSawtooth(benchmark::State& state) {
  const motomu::Scenario sc = paperScenario();
  for (auto _ : state) {
    const motomu::SimulationResult r = motomu::simulateTruth(sc);
    benchmark::DoNotOptimize(r.log.samples.data());
  }
}
BENCHMARK(BM_SimulateTruthPaperSawtooth)->Unit(benchmark::kMillisecond)->Iterations(3);

/// What each further seed costs with the truth simulated once: the full SimulationResult
/// (truth copied), and the samples alone (applySensors).
void BM_ResamplePaperSawtooth(benchmark::State& state) {
  motomu::Scenario sc = paperScenario();
  const motomu::SimulationResult truth = motomu::simulateTruth(sc);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const motomu::SimulationResult r = motomu::resample(sc, truth, seed++);
    benchmark::DoNotOptimize(r.log.samples.data());
  }
}
BENCHMARK(BM_ResamplePaperSawtooth)->Unit(benchmark::kMillisecond);

void BM_ApplySensorsPaperSawtooth(benchmark::State& state) {
  motomu::Scenario sc = paperScenario();
  const motomu::SimulationResult truth = motomu::simulateTruth(sc);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const std::vector<motomu::Sample> s =
        motomu::applySensors(sc.sensors, truth.log.samples, seed++);
    benchmark::DoNotOptimize(s.data());
  }
}
BENCHMARK(BM_ApplySensorsPaperSawtooth)->Unit(benchmark::kMillisecond);

/// A bike at 65 rad/s rear wheel speed (100 Hz frames), a_x with orders 1 and 2 of ratio 5.4.
struct VibratingStream {
  double t = 0.0, angle = 0.0;
  int k = 0;
  double ax() const {
    return 0.5 + 0.1 * std::sin(5.4 * angle) + 0.3 * std::sin(10.8 * angle + 1.0);
  }
  double omega2() const { return k % 10 == 0 ? 65.0 : std::numeric_limits<double>::quiet_NaN(); }
  void next() {
    t += 1e-3;
    angle += 65.0e-3;
    ++k;
  }
};

motomu::VibrationOptions fourOrders(double ratio) {
  motomu::VibrationOptions o;
  o.orders = {0.5, 1.0, 1.5, 2.0};
  o.engine_ratio = ratio;
  return o;
}

/// One sample through the canceller (the shipped four orders, ratio known).
void BM_VibrationCancellerFilter(benchmark::State& state) {
  motomu::VibrationCanceller c(fourOrders(5.4));
  VibratingStream s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.filter(s.t, s.ax(), s.omega2(), false, 50.0));
    s.next();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VibrationCancellerFilter);

/// The ratio search: a fresh canceller (ratio auto, search window 1 s) fed until it has found
/// the ratio; the time is that of one search plus a second of collecting.
void BM_VibrationRatioSearch(benchmark::State& state) {
  for (auto _ : state) {
    motomu::VibrationCanceller c(fourOrders(0.0));
    VibratingStream s;
    while (c.ratio() == 0.0 && s.t < 3.0) {
      benchmark::DoNotOptimize(c.filter(s.t, s.ax(), s.omega2(), false, 50.0));
      s.next();
    }
    if (c.ratio() == 0.0) state.SkipWithError("no ratio found");
  }
}
BENCHMARK(BM_VibrationRatioSearch)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
