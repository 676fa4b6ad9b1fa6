/// @file test_ekf_error_states.cpp
/// The sensor and road error states of the joint EKF (b, gamma, rho, c_1, c_2 of the shared
/// model): exact (AD) Jacobians against finite differences at the awkward points, the
/// structure of the new entries, the options, and the filter finding a rear-radius and a
/// brake-torque error of a simulated plant while mu_max stays where the error-free run puts it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "../common/error_logs.hpp"
#include "joint_model_check.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {
namespace {

const EstimatorModel& model() { return test::defaultModel(); }

struct Point {
  std::string name;
  double vx, kappa1, kappa2, mu, t1, t2, ax_prev;
};

// Zero slip, small slip, near the peak (driving, braking), a locked front wheel, a spinning
// rear, near standstill (below v_min).
const Point kPoints[] = {
    {"zero_slip", 15.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0},
    {"small_slip", 20.0, -0.005, 0.01, 1.1, -50.0, 80.0, 0.2},
    {"near_peak_drive", 20.0, 0.0, 0.09, 0.9, 0.0, 600.0, 3.0},
    {"near_peak_brake", 18.0, -0.1, 0.0, 0.8, -700.0, 0.0, -5.0},
    {"front_locked", 12.0, -1.0, 0.0, 0.7, -900.0, 0.0, -6.0},
    {"rear_spinning", 10.0, 0.0, 0.6, 0.5, 0.0, 600.0, 2.0},
    {"near_standstill", 0.3, 0.0, 0.05, 1.0, 0.0, 20.0, 0.1},
};

double omegaFor(double vx, double kappa, double r, double v_min) {
  return (vx + kappa * std::max(std::abs(vx), v_min)) / r;
}

constexpr int kB = theta::kAxOffset - theta::kAxOffset;
constexpr int kGamma = theta::kGrade - theta::kAxOffset;
constexpr int kRho = theta::kRadiusScale - theta::kAxOffset;
constexpr int kC1 = theta::kTorqueScaleFront - theta::kAxOffset;
constexpr int kC2 = theta::kTorqueScaleRear - theta::kAxOffset;

template <int NK>
void checkJointModel(const Point& p, const double (&errors)[theta::kErrorCount]) {
  using Model = JointModelT<NK, ErrorStates::kAll>;
  const BoundedScale kb{0.5, 1.6};
  const Model jm(FrictionModel(model(), FrictionModelSettings{}), kb);
  constexpr int N = Model::kStates;
  constexpr int e0 = Model::kOffsetIndex;
  static_assert(e0 + theta::kErrorCount == N, "the errors are the last states");
  typename Model::template StateT<double> x;
  x.template head<4>() << p.vx, omegaFor(p.vx, p.kappa1, model().bike.radius_front, model().v_min),
      omegaFor(p.vx, p.kappa2, model().bike.radius_rear, model().v_min), p.mu;
  if constexpr (NK == 1) x(joint::kStiffness) = kb.coordinate(0.9);
  for (int i = 0; i < theta::kErrorCount; ++i) x(e0 + i) = errors[i];
  ModelInput u;
  u.dt = 1e-3;
  u.torques = {p.t1, p.t2};
  u.op = jm.model().operatingPoint(loadsFromAcceleration(model().bike, p.ax_prev - errors[kB]));
  u.substeps = jm.model().substeps(u.dt, jm.slipRate(u, x, p.vx));
  const std::string what = p.name + " NK=" + std::to_string(NK);
  const auto [f, h] = test::checkedJacobians(jm, x, u, what);
  // The accelerometer measures the specific force plus b: da_x/db = 1 and no grade in it
  // (the grade takes gamma from dv_x/dt and gives it back to a_x).
  EXPECT_DOUBLE_EQ(h(joint::kAx, e0 + kB), 1.0) << what;
  EXPECT_NEAR(h(joint::kAx, e0 + kGamma), 0.0, 1e-12) << what;
  // The grade decelerates the bike: dv_x(t + dt)/dgamma = -dt (to first order).
  EXPECT_NEAR(f(joint::kVx, e0 + kGamma), -u.dt, 0.5 * u.dt) << what;
  // The brake torque scale acts on the front wheel, the drive torque's on the rear (the other
  // wheel feels it within a step only through v_x).
  if (p.vx > 5.0) {  // near standstill the slips couple the wheels strongly through v_min
    EXPECT_LE(std::abs(f(joint::kOmega2, e0 + kC1)), 0.05 * std::abs(f(joint::kOmega1, e0 + kC1)))
        << what;
    EXPECT_LE(std::abs(f(joint::kOmega1, e0 + kC2)), 0.05 * std::abs(f(joint::kOmega2, e0 + kC2)))
        << what;
  }
  if (p.t1 != 0.0) {
    EXPECT_NE(f(joint::kOmega1, e0 + kC1), 0.0) << what;
  }
  if (p.t2 != 0.0) {
    EXPECT_NE(f(joint::kOmega2, e0 + kC2), 0.0) << what;
  }
  // Every error is constant in the model.
  for (int i = 0; i < theta::kErrorCount; ++i) {
    for (int j = 0; j < N; ++j) EXPECT_EQ(f(e0 + i, j), j == e0 + i ? 1.0 : 0.0) << what;
  }
}

TEST(ErrorStates, JointJacobiansMatchFiniteDifferences) {
  const double nominal[theta::kErrorCount] = {0.0, 0.0, 1.0, 1.0, 1.0};
  const double off[theta::kErrorCount] = {0.15, 0.4, 0.985, 1.0 / 1.15, 1.05};
  for (const Point& p : kPoints) {
    checkJointModel<0>(p, nominal);
    checkJointModel<0>(p, off);
    checkJointModel<1>(p, off);
  }
}

TEST(ErrorStates, AtTheirNominalValuesTheModelIsThePlainOne) {
  const FrictionModel fm(model(), FrictionModelSettings{});
  const JointModelT<0, ErrorStates::kAll> all(fm);
  const JointModelT<0> plain(fm);
  JointModelT<0, ErrorStates::kAll>::StateT<double> x;
  x << 20.0, 67.0, 66.5, 1.1, 0.0, 0.0, 1.0, 1.0, 1.0;
  ModelInput u;
  u.torques = {-300.0, 150.0};
  u.op = fm.operatingPoint(loadsFromAcceleration(model().bike, -2.0));
  u.substeps = 2;
  const auto ya = all.measurement<double>(x, u);
  const auto yp = plain.measurement<double>(x.head<4>(), u);
  const auto xa = all.transition<double>(x, u);
  const auto xp = plain.transition<double>(x.head<4>(), u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ya(i), yp(i));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(xa(i), xp(i));
  // A rear radius 1 % small is the plain model on a bike whose rear radius is 1 % small.
  x(JointModelT<0, ErrorStates::kAll>::kOffsetIndex + kRho) = 0.99;
  EstimatorModel small = model();
  small.bike.radius_rear *= 0.99;
  const JointModelT<0> smaller(FrictionModel(small, FrictionModelSettings{}));
  const auto ys = smaller.transition<double>(x.head<4>(), u);
  const auto yr = all.transition<double>(x, u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(yr(i), ys(i), 1e-12 * (1.0 + std::abs(ys(i))));
}

using test::optionError;

TEST(ErrorStates, OptionsAreCheckedAndTheFactoryPicksTheLayout) {
  const EkfOptions read = EkfOptions::fromConfig(
      ConfigMap(YAML::Load("{grade: {mode: estimate, sigma0: 0.2, q: 0.02}, radius_scale: {mode: "
                           "estimate}, torque_scale: {q: 1.0e-7}}"),
                "<test>"),
      EkfVariant::kJoint);
  EXPECT_EQ(read.grade.mode, AxOffsetMode::kEstimate);
  EXPECT_DOUBLE_EQ(read.grade.sigma0, 0.2);
  EXPECT_DOUBLE_EQ(read.grade.q, 0.02);
  EXPECT_EQ(read.radius_scale.mode, AxOffsetMode::kEstimate);
  EXPECT_DOUBLE_EQ(read.radius_scale.sigma0, 0.02);
  EXPECT_EQ(read.torque_scale.mode, AxOffsetMode::kFixed);
  EXPECT_DOUBLE_EQ(read.torque_scale.q, 1e-7);
  EXPECT_EQ(errorStates(read), ErrorStates::kAll);
  EXPECT_EQ(errorStates(EkfOptions::defaults(EkfVariant::kJoint)), ErrorStates::kNone);
  for (const char* key : {"grade", "radius_scale", "torque_scale"}) {
    const std::string k(key);
    EXPECT_NE(optionError(k + ": {mode: learn}").find("key '" + k + ".mode'"), std::string::npos)
        << optionError(k + ": {mode: learn}");
    EXPECT_NE(optionError(k + ": {sigma0: 0}").find(k + ".sigma0"), std::string::npos);
    EXPECT_NE(optionError(k + ": {q: -1}").find(k + ".q"), std::string::npos);
    EXPECT_NE(optionError(k + ": {bias: 1}").find(k + ".bias"), std::string::npos);
    EXPECT_NE(optionError(k + ": {learn_below: 0}").find(k + ".learn_below"), std::string::npos);
    EXPECT_NE(optionError(k + ": {mode: estimate}", EkfVariant::kSwitching).find(k + ".mode"),
              std::string::npos);
  }
  // The estimate reports what is estimated; a fixed error of the full layout stays nominal.
  const Estimate e = makeJointEkf(model(), read)->update({});
  EXPECT_TRUE(e.grade.estimated);
  EXPECT_TRUE(e.radius_scale.estimated);
  EXPECT_FALSE(e.torque_scale_front.estimated);
  EXPECT_FALSE(e.ax_offset_estimated);
  EXPECT_DOUBLE_EQ(e.radius_scale.value, 1.0);
  EXPECT_DOUBLE_EQ(e.radius_scale.sigma, 0.02);
  EXPECT_DOUBLE_EQ(e.torque_scale_front.value, 1.0);
  EXPECT_THROW(JointEkf(model(), read), std::invalid_argument);
}

/// The last estimate of the first 34 s of paper_sawtooth (10 s after its step back to
/// lambda = 1), with or without the radius and brake-torque errors.
Estimate runWithErrors(bool errors, Estimator* est) {
  const MeasurementLog log = motomu::test::radiusAndBrakeErrorLog(34.0, errors);
  Estimate e;
  for (const Sample& s : log.samples) {
    e = est->update(s);
    EXPECT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.radius_scale.value) &&
                std::isfinite(e.torque_scale_front.value));
  }
  return e;
}

TEST(ErrorStates, RadiusAndBrakeGainAreFoundAndMuMaxKeptWhereTheErrorFreeRunPutsIt) {
  EkfOptions o = EkfOptions::defaults(EkfVariant::kJoint);
  o.radius_scale.mode = AxOffsetMode::kEstimate;
  o.torque_scale.mode = AxOffsetMode::kEstimate;
  auto clean = makeJointEkf(model(), o);
  auto erroneous = makeJointEkf(model(), o);
  auto plain = makeJointEkf(model(), EkfOptions::defaults(EkfVariant::kJoint));
  const Estimate ec = runWithErrors(false, clean.get());
  const Estimate ee = runWithErrors(true, erroneous.get());
  const Estimate ep = runWithErrors(true, plain.get());
  // The radius ratio and the brake torque scale: what the errors are, relative to the
  // error-free run (the simplified model's own mismatch shows in both).
  EXPECT_NEAR(ee.radius_scale.value / ec.radius_scale.value, 0.99, 0.002);
  EXPECT_NEAR(ee.torque_scale_front.value / ec.torque_scale_front.value, 1.0 / 1.15, 0.04);
  EXPECT_LT(ee.radius_scale.sigma, 0.002);
  // mu_max (truth 1.369 over the last 10 s): with the errors estimated it ends where the
  // error-free run does; the plain filter does not.
  EXPECT_NEAR(ee.mu_max, ec.mu_max, 0.03 * ec.mu_max);
  EXPECT_GT(std::abs(ep.mu_max - ec.mu_max), 3.0 * std::abs(ee.mu_max - ec.mu_max));
}

TEST(ErrorStates, AnErrorLearntBelowAUtilisationIsAConsiderStateAboveIt) {
  // The radius ratio learnt only while |a_x| / (g mu_hat) <= 0.25: between two samples above it
  // the estimate does not move (the random walk still widens its sigma); without learn_below it
  // moves there too, and with it the ratio is still found (from the lightly loaded samples).
  EkfOptions o = EkfOptions::defaults(EkfVariant::kJoint);
  o.radius_scale.mode = AxOffsetMode::kEstimate;
  o.torque_scale.mode = AxOffsetMode::kEstimate;
  EkfOptions gated = o;
  gated.radius_scale.learn_below = 0.25;
  auto always = makeJointEkf(model(), o);
  auto below = makeJointEkf(model(), gated);
  const MeasurementLog log = motomu::test::radiusAndBrakeErrorLog(34.0, true);
  const double g = model().bike.gravity;
  Estimate pa, pb;
  int above = 0, moved_always = 0, moved_below = 0, learnt_below = 0;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const Sample& s = log.samples[k];
    const Estimate ea = always->update(s), eb = below->update(s);
    if (k > 0 && std::isfinite(s.ax)) {
      // The utilisation the filter uses: a_x of this sample against the previous mu_hat.
      if (std::abs(s.ax) / (g * pb.mu_max) > 0.25) {
        ++above;
        if (eb.radius_scale.value != pb.radius_scale.value) ++moved_below;
        if (ea.radius_scale.value != pa.radius_scale.value) ++moved_always;
      } else if (eb.radius_scale.value != pb.radius_scale.value) {
        ++learnt_below;
      }
    }
    pa = ea;
    pb = eb;
  }
  EXPECT_GT(above, 1000);
  EXPECT_EQ(moved_below, 0);
  EXPECT_GT(moved_always, above / 2);
  EXPECT_GT(learnt_below, 1000);
  EXPECT_NEAR(pb.radius_scale.value / pa.radius_scale.value, 1.0, 0.003);
  EXPECT_TRUE(pb.radius_scale.estimated);
}

}  // namespace
}  // namespace motomu::ekf
