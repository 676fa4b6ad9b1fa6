/// @file micro_ekf.cpp
/// Google-Benchmark micro benchmark: one update of each friction EKF (ekf-paper, ekf) with the
/// shipped configs, on a recorded stream of paper_sawtooth samples (e = 0.8, replayed in a loop
/// so every phase - drive, brake, coasting, hand-over - is in the mix). Also the two halves of
/// an update (predict, measurement update) of the joint filter's core. Goal: <= 1 us per
/// update; with the slip stiffness estimated (one shared k, or k_1, k_2) <= 1.5 us. Also the
/// joint filter with the sensor and road error states and the production config.
#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/ekf/ekf_core.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "sawtooth_stream.hpp"

namespace {

void estimatorUpdate(benchmark::State& state, const std::string& name) {
  auto estimator = motomu::estimatorRegistry().buildFromFile(motomu::estimatorConfigPath(name));
  motomu::micro::LoopedStream stream;
  for (auto _ : state) benchmark::DoNotOptimize(estimator->update(stream.next()));
  state.SetItemsProcessed(state.iterations());
}

void BM_EkfPaperUpdate(benchmark::State& state) { estimatorUpdate(state, "ekf-paper"); }
void BM_EkfJointUpdate(benchmark::State& state) { estimatorUpdate(state, "ekf"); }

/// The shipped joint EKF with slip_stiffness {mode: estimate, per_tyre: PER_TYRE}.
void jointStiffnessUpdate(benchmark::State& state, bool per_tyre) {
  YAML::Node cfg = YAML::LoadFile(motomu::estimatorConfigPath("ekf"));
  cfg["options"]["slip_stiffness"]["mode"] = "estimate";
  cfg["options"]["slip_stiffness"]["per_tyre"] = per_tyre;
  auto estimator =
      motomu::estimatorRegistry().build(motomu::ConfigMap(cfg, motomu::estimatorConfigPath("ekf")));
  motomu::micro::LoopedStream stream;
  for (auto _ : state) benchmark::DoNotOptimize(estimator->update(stream.next()));
  state.SetItemsProcessed(state.iterations());
}
void BM_EkfJointStiffnessUpdate(benchmark::State& state) { jointStiffnessUpdate(state, false); }

/// The shipped joint EKF with the five sensor and road errors as states (ErrorStates::kAll).
void BM_EkfJointErrorStatesUpdate(benchmark::State& state) {
  YAML::Node cfg = YAML::LoadFile(motomu::estimatorConfigPath("ekf"));
  for (const char* key : {"ax_offset", "grade", "radius_scale", "torque_scale"})
    cfg["options"][key]["mode"] = "estimate";
  auto estimator =
      motomu::estimatorRegistry().build(motomu::ConfigMap(cfg, motomu::estimatorConfigPath("ekf")));
  motomu::micro::LoopedStream stream;
  for (auto _ : state) benchmark::DoNotOptimize(estimator->update(stream.next()));
  state.SetItemsProcessed(state.iterations());
}
/// The production EKF (ekf-production.yaml: aligned CAN wheel speeds, inverted drive-torque
/// lag, error states) on the same stream.
void BM_EkfProductionUpdate(benchmark::State& state) { estimatorUpdate(state, "ekf-production"); }
void BM_EkfJointStiffnessPerTyreUpdate(benchmark::State& state) {
  jointStiffnessUpdate(state, true);
}

/// The joint core alone at a driving point: predict (RK4 + AD Jacobian) and update (AD
/// measurement Jacobian, 3-row Joseph update).
struct JointCore {
  motomu::EstimatorModel model = motomu::EstimatorModel::fromConfig(
      motomu::ConfigMap(YAML::Load("simplified_mf: {}"), "<micro>"));
  motomu::ekf::JointModel jm{motomu::FrictionModel(model, motomu::FrictionModelSettings{})};
  motomu::ekf::ExtendedKalmanFilter<motomu::ekf::JointModel> ekf;
  motomu::ekf::ModelInput u;
  Eigen::Matrix4d q = Eigen::Vector4d(5e-7, 2e-3, 2e-3, 2e-5).asDiagonal();
  Eigen::Matrix3d r = Eigen::Vector3d(0.05 * 0.05, 0.09, 0.09).asDiagonal();
  Eigen::Vector3d y;
  JointCore() {
    ekf.x << 20.0, 20.0 / model.bike.radius_front, 20.6 / model.bike.radius_rear, 1.1;
    ekf.P = Eigen::Vector4d(0.01, 0.1, 0.1, 0.04).asDiagonal();
    const auto loads = motomu::loadsFromAcceleration(model.bike, 3.0);
    u.dt = 1e-3;
    u.torques.rear = 400.0;
    u.op = jm.model().operatingPoint(loads);
    u.substeps = 1;
    y << 3.0, ekf.x(1), ekf.x(2);
  }
};

void BM_EkfJointCorePredict(benchmark::State& state) {
  JointCore c;
  const auto x0 = c.ekf.x;
  const auto p0 = c.ekf.P;
  for (auto _ : state) {
    c.ekf.x = x0;
    c.ekf.P = p0;
    c.ekf.predict(c.jm, c.u, c.q);
    benchmark::DoNotOptimize(c.ekf.P);
  }
}

void BM_EkfJointCoreUpdate(benchmark::State& state) {
  JointCore c;
  const auto x0 = c.ekf.x;
  const auto p0 = c.ekf.P;
  const Eigen::Vector4d ones = Eigen::Vector4d::Ones();
  for (auto _ : state) {
    c.ekf.x = x0;
    c.ekf.P = p0;
    benchmark::DoNotOptimize(c.ekf.update(c.jm, c.u, c.y, c.r, 25.0, ones));
  }
}

BENCHMARK(BM_EkfPaperUpdate);
BENCHMARK(BM_EkfJointUpdate);
BENCHMARK(BM_EkfJointStiffnessUpdate);
BENCHMARK(BM_EkfJointErrorStatesUpdate);
BENCHMARK(BM_EkfProductionUpdate);
BENCHMARK(BM_EkfJointStiffnessPerTyreUpdate);
BENCHMARK(BM_EkfJointCorePredict);
BENCHMARK(BM_EkfJointCoreUpdate);

}  // namespace

BENCHMARK_MAIN();
