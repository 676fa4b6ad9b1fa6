/// @file test_ekf_ax_offset.cpp
/// The accelerometer offset b of the joint EKF (a_x = dv_x/dt + b): exact (AD) Jacobians of
/// the augmented model against finite differences at the awkward points (zero slip, near the
/// peak, wheel lock, near standstill), the options, and the filter finding a constant offset on
/// a simulated log while mu_max stays where the offset-free filter puts it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "joint_model_check.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::ekf {
namespace {

const EstimatorModel& model() { return test::defaultModel(); }

struct Point {
  std::string name;
  double vx, kappa1, kappa2, mu, b, t1, t2, ax_prev;
};

// Zero slip, small slip with an offset, near the peak (driving, braking), a locked front
// wheel, a spinning rear, near standstill (below v_min), a large offset.
const Point kPoints[] = {
    {"zero_slip", 15.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0},
    {"small_slip", 20.0, -0.005, 0.01, 1.1, 0.2, -50.0, 80.0, 0.2},
    {"near_peak_drive", 20.0, 0.0, 0.09, 0.9, -0.3, 0.0, 600.0, 3.0},
    {"near_peak_brake", 18.0, -0.1, 0.0, 0.8, 0.15, -700.0, 0.0, -5.0},
    {"front_locked", 12.0, -1.0, 0.0, 0.7, 0.1, -900.0, 0.0, -6.0},
    {"rear_spinning", 10.0, 0.0, 0.6, 0.5, -0.1, 0.0, 600.0, 2.0},
    {"near_standstill", 0.3, 0.0, 0.05, 1.0, 0.05, 0.0, 20.0, 0.1},
    {"large_offset", 20.0, -0.02, 0.03, 1.0, 2.5, -100.0, 100.0, 0.0},
};

double omegaFor(double vx, double kappa, double r, double v_min) {
  return (vx + kappa * std::max(std::abs(vx), v_min)) / r;
}

template <int NK>
void checkJointModel(const Point& p) {
  using Model = JointModelT<NK, ErrorStates::kAxOffset>;
  const BoundedScale kb{0.5, 1.6};
  const Model jm(FrictionModel(model(), FrictionModelSettings{}), kb);
  constexpr int N = Model::kStates;
  constexpr int b = Model::kOffsetIndex;
  static_assert(b == N - 1, "the offset is the last state");
  typename Model::template StateT<double> x;
  x.template head<4>() << p.vx, omegaFor(p.vx, p.kappa1, model().bike.radius_front, model().v_min),
      omegaFor(p.vx, p.kappa2, model().bike.radius_rear, model().v_min), p.mu;
  if constexpr (NK == 1) x(joint::kStiffness) = kb.coordinate(0.9);
  x(b) = p.b;
  ModelInput u;
  u.dt = 1e-3;
  u.torques = {p.t1, p.t2};
  u.op = jm.model().operatingPoint(loadsFromAcceleration(model().bike, p.ax_prev - p.b));
  u.substeps = jm.model().substeps(u.dt, jm.slipRate(u, x, p.vx));
  const std::string what = p.name + " NK=" + std::to_string(NK);
  const auto [f, h] = test::checkedJacobians(jm, x, u, what);
  // b is what the sensor adds: da_x/db = 1, no wheel speed and no dynamics depend on it.
  EXPECT_DOUBLE_EQ(h(joint::kAx, b), 1.0) << what;
  EXPECT_DOUBLE_EQ(h(joint::kOmega1Meas, b), 0.0) << what;
  EXPECT_DOUBLE_EQ(h(joint::kOmega2Meas, b), 0.0) << what;
  for (int i = 0; i < N; ++i) EXPECT_DOUBLE_EQ(f(i, b), i == b ? 1.0 : 0.0) << what;
  // The a_x of the offset model is the fixed model's plus b.
  const JointModelT<NK> fixed(FrictionModel(model(), FrictionModelSettings{}), kb);
  const auto y = jm.template measurement<double>(x, u);
  const auto y0 = fixed.template measurement<double>(x.template head<N - 1>(), u);
  EXPECT_NEAR(y(joint::kAx), y0(joint::kAx) + p.b, 1e-12) << p.name;
}

TEST(AxOffset, JointJacobiansMatchFiniteDifferences) {
  for (const Point& p : kPoints) {
    checkJointModel<0>(p);
    checkJointModel<1>(p);
  }
}

EkfOptions offsetOptions() {
  EkfOptions o = EkfOptions::defaults(EkfVariant::kJoint);
  o.ax_offset.mode = AxOffsetMode::kEstimate;
  return o;
}

using test::optionError;

TEST(AxOffset, OptionsAreCheckedAndTheFactoryPicksTheLayout) {
  const Estimate plain =
      makeJointEkf(model(), EkfOptions::defaults(EkfVariant::kJoint))->update({});
  EXPECT_FALSE(plain.ax_offset_estimated);
  const Estimate with = makeJointEkf(model(), offsetOptions())->update({});
  EXPECT_TRUE(with.ax_offset_estimated);
  EXPECT_EQ(with.ax_offset, 0.0);
  EXPECT_DOUBLE_EQ(with.ax_offset_sigma, offsetOptions().ax_offset.sigma0);
  EXPECT_THROW(JointEkf(model(), offsetOptions()), std::invalid_argument);
  const EkfOptions read = EkfOptions::fromConfig(
      ConfigMap(YAML::Load("ax_offset: {mode: estimate, sigma0: 0.2, q: 2.0e-5}"), "<test>"),
      EkfVariant::kJoint);
  EXPECT_EQ(read.ax_offset.mode, AxOffsetMode::kEstimate);
  EXPECT_DOUBLE_EQ(read.ax_offset.sigma0, 0.2);
  EXPECT_DOUBLE_EQ(read.ax_offset.q, 2e-5);
  EXPECT_NE(optionError("ax_offset: {mode: learn}").find("key 'ax_offset.mode'"), std::string::npos)
      << optionError("ax_offset: {mode: learn}");
  EXPECT_NE(optionError("ax_offset: {sigma0: -1}").find("ax_offset.sigma0"), std::string::npos)
      << optionError("ax_offset: {sigma0: -1}");
  EXPECT_NE(optionError("ax_offset: {bias: 0.1}").find("ax_offset.bias"), std::string::npos)
      << optionError("ax_offset: {bias: 0.1}");
  // The paper's filter stays the paper's.
  EXPECT_NE(
      optionError("ax_offset: {mode: estimate}", EkfVariant::kSwitching).find("ax_offset.mode"),
      std::string::npos);
}

/// The last estimate of the first 34 s of paper_sawtooth (10 s after its step back to
/// lambda = 1) with an accelerometer bias.
Estimate runBiased(double bias, Estimator* est) {
  Scenario sc = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                       "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.duration = 34.0;
  sc.sensors.bias.ax = bias;
  const MeasurementLog log = simulate(sc).log;
  Estimate e;
  for (const Sample& s : log.samples) {
    e = est->update(s);
    EXPECT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.ax_offset) &&
                std::isfinite(e.ax_offset_sigma));
  }
  return e;
}

TEST(AxOffset, ConstantOffsetIsFoundAndMuMaxKeptWhereTheUnbiasedRunPutsIt) {
  auto unbiased = makeJointEkf(model(), offsetOptions());
  auto biased = makeJointEkf(model(), offsetOptions());
  auto fixed = makeJointEkf(model(), EkfOptions::defaults(EkfVariant::kJoint));
  const Estimate eu = runBiased(0.0, unbiased.get());
  const Estimate eb = runBiased(0.3, biased.get());
  const Estimate ef = runBiased(0.3, fixed.get());
  // The offset: near 0 without a bias, near the bias with one (the difference is the bias:
  // the simplified model's own mismatch shows in both).
  EXPECT_LT(std::abs(eu.ax_offset), 0.1);
  EXPECT_NEAR(eb.ax_offset - eu.ax_offset, 0.3, 0.05);
  EXPECT_LT(eb.ax_offset_sigma, 0.05);
  // mu_max (truth 1.369 over the last 10 s): the biased run with the offset estimated ends
  // where the unbiased one does; the fixed filter does not.
  EXPECT_NEAR(eb.mu_max, eu.mu_max, 0.03 * eu.mu_max);
  EXPECT_GT(std::abs(ef.mu_max - eu.mu_max), std::abs(eb.mu_max - eu.mu_max));
}

}  // namespace
}  // namespace motomu::ekf
