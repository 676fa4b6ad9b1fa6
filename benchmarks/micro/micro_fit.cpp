/// @file micro_fit.cpp
/// `fitMagicFormula` on 500 synthetic mu-kappa points (5 loads x 100 slips of the rear tyre,
/// seeded noise 0.01 on mu) with 6 parameters (LMUX, PDX2, LKX, PKX2, PEX1, PCX1): the default
/// (LM, 4 starts), one start, the CRS2 global stage, and one residual + AD Jacobian evaluation.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "motomu/core/config.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/identification/bike_simplified_fit.hpp"
#include "motomu/identification/mf_fit.hpp"

namespace {

using namespace motomu;
using namespace motomu::identification;

MfTyre baseTyre() { return MfTyre::fromFile(dataPath("data/tyres/rear_180_55_ZR17.tir")); }

FitData points500() {
  MfTyre truth = baseTyre();
  truth.lmux = 0.75;
  truth.pdx2 = -0.1;
  truth.lkx = 1.1;
  truth.pkx2 = -3.0;
  truth.pex1 = 0.1;
  truth.pcx1 = 1.55;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  FitData d;
  d.source = "micro_fit";
  d.target = FitTarget::kFriction;
  for (double fz : {800.0, 1200.0, 1600.0, 2000.0, 2400.0}) {
    for (int i = 0; i < 100; ++i) {
      FitPoint p;
      p.fz = fz;
      p.kappa = -0.3 + 0.6 * i / 99.0;
      p.value = pureLongitudinalForce<double>(truth, fz, p.kappa, 0.0, 10.0).fx / fz + noise(rng);
      d.points.push_back(p);
    }
  }
  return d;
}

MfFitOptions sixParameters() {
  MfFitOptions o;
  o.parameters = {"LMUX", "PDX2", "LKX", "PKX2", "PEX1", "PCX1"};
  return o;
}

void runFit(benchmark::State& state, const MfFitOptions& o) {
  const MfTyre base = baseTyre();
  const FitData d = points500();
  int iterations = 0;
  for (auto _ : state) {
    const MfFitResult r = fitMagicFormula(base, d, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.rmse);
  }
  state.counters["lm_iterations"] = iterations;
}

void BM_Fit500Points6ParamsDefault(benchmark::State& state) { runFit(state, sixParameters()); }
BENCHMARK(BM_Fit500Points6ParamsDefault)->Unit(benchmark::kMillisecond);

void BM_Fit500Points6ParamsOneStart(benchmark::State& state) {
  MfFitOptions o = sixParameters();
  o.starts = 1;
  runFit(state, o);
}
BENCHMARK(BM_Fit500Points6ParamsOneStart)->Unit(benchmark::kMillisecond);

void BM_Fit500Points6ParamsGlobalCrs2(benchmark::State& state) {
  MfFitOptions o = sixParameters();
  o.global = GlobalAlgorithm::kCrs2;
  runFit(state, o);
}
BENCHMARK(BM_Fit500Points6ParamsGlobalCrs2)->Unit(benchmark::kMillisecond);

void BM_Residuals500Points6ParamsJacobian(benchmark::State& state) {
  const MfTyre base = baseTyre();
  const FitData d = points500();
  const std::vector<MfParameter> ids = {MfParameter::kLmux, MfParameter::kPdx2, MfParameter::kLkx,
                                        MfParameter::kPkx2, MfParameter::kPex1, MfParameter::kPcx1};
  const MfResiduals p(base, d, ids);
  Eigen::VectorXd x(6), r;
  for (int j = 0; j < 6; ++j) x(j) = parameterValue(base, ids[j]);
  Eigen::MatrixXd jac;
  for (auto _ : state) {
    p.evaluate(x, r, &jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_Residuals500Points6ParamsJacobian)->Unit(benchmark::kMicrosecond);

SimplifiedMfFitRequest sportTourer() {
  SimplifiedMfFitRequest r;
  r.bike = BikeParameters::fromYamlFile(dataPath("data/bikes/sport_tourer.yaml"));
  r.front = MfTyre::fromFile(dataPath("data/tyres/front_120_70_ZR17.tir"));
  r.rear = baseTyre();
  r.same_tyres = false;
  return r;
}

void BM_SimplifiedFitGridPoints(benchmark::State& state) {
  const SimplifiedMfFitRequest r = sportTourer();
  for (auto _ : state) {
    const auto front = bikeSlipPoints(r.bike, r.front, r.rear, 1);
    const auto rear = bikeSlipPoints(r.bike, r.front, r.rear, 2);
    benchmark::DoNotOptimize(front.data());
    benchmark::DoNotOptimize(rear.data());
  }
}
BENCHMARK(BM_SimplifiedFitGridPoints)->Unit(benchmark::kMillisecond);

void BM_SimplifiedFitForBikeOwnTyres(benchmark::State& state) {
  const SimplifiedMfFitRequest r = sportTourer();
  for (auto _ : state) {
    const BikeSimplifiedFit fit = fitSimplifiedMfForBike(r);
    benchmark::DoNotOptimize(fit.outcome.front.kx1);
  }
}
BENCHMARK(BM_SimplifiedFitForBikeOwnTyres)->Unit(benchmark::kMillisecond);

void BM_SimplifiedFitCacheHit(benchmark::State& state) {
  const SimplifiedMfFitRequest r = sportTourer();
  const SimplifiedMfFitter fitter = cachedSimplifiedMfFitter();
  fitter(r);
  for (auto _ : state) {
    const SimplifiedMfFitOutcome o = fitter(r);
    benchmark::DoNotOptimize(o.front.kx1);
  }
}
BENCHMARK(BM_SimplifiedFitCacheHit)->Unit(benchmark::kMillisecond);

/// `mhe` with `simplified_mf: fit` built through the harness registry (cache warm after the
/// first build) against the same config with the shipped fitted file.
void buildMhe(benchmark::State& state, const char* model) {
  const std::string path = dataPath("benchmarks/estimators/mhe.yaml");
  YAML::Node config = YAML::Clone(loadYamlFile(path));
  config["model"] = YAML::Load(model);
  for (auto _ : state) {
    auto e = estimatorRegistry().build(ConfigMap(config, path));
    benchmark::DoNotOptimize(e.get());
  }
}
void BM_BuildMheSimplifiedMfFit(benchmark::State& state) {
  buildMhe(state, "{simplified_mf: fit, same_tyres: false}");
}
BENCHMARK(BM_BuildMheSimplifiedMfFit)->Unit(benchmark::kMillisecond);
void BM_BuildMheSimplifiedMfFile(benchmark::State& state) {
  buildMhe(state, "{simplified_mf_file: ../../data/tyres/simplified_sport_tourer.yaml}");
}
BENCHMARK(BM_BuildMheSimplifiedMfFile)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
