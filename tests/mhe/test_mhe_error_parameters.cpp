/// @file test_mhe_error_parameters.cpp
/// The MHE model with the sensor and road errors (b, gamma, rho, c_1, c_2) as window
/// parameters: exact (AD) derivatives of an interval's next state and residuals against the
/// shared FD checker (zero slip, small slip, near the peak, a locked wheel), the parameters'
/// bounds, random walks and known (fixed) ones, and the estimator finding a rear-radius and a
/// brake-torque error of a simulated plant.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "../common/error_logs.hpp"
#include "default_model.hpp"
#include "mhe_model_check.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"

namespace motomu::mhe {
namespace {

using test_support::perWheelModel;

MotorcycleModelSettings settings() {
  MotorcycleModelSettings s;
  s.shared.ax_offset.mode = AxOffsetMode::kEstimate;
  s.shared.grade.mode = AxOffsetMode::kEstimate;
  s.shared.radius_scale.mode = AxOffsetMode::kEstimate;
  s.shared.torque_scale.mode = AxOffsetMode::kFixed;  // known constants at 1
  s.shared.grade.q = 0.02;
  return s;
}

using Model = MotorcycleMheModel<false, 1, MheErrors::kAll>;

void checkDerivatives(const std::string& what, double slip1, double slip2, double t1, double t2) {
  const Model m(perWheelModel(), settings());
  std::vector<MheSample> s(5);
  for (MheSample& x : s) {
    x.h = 1e-3;
    x.t1 = t1;
    x.t2 = t2;
    x.ax = -1.0;
    x.omega1 = 20.0 * (1.0 + slip1) / perWheelModel().bike.radius_front;
    x.omega2 = 20.0 * (1.0 + slip2) / perWheelModel().bike.radius_rear;
  }
  const MheInterval d = m.makeInterval(s, 20.0, 0.0, 1.1, 1.1, 0.1);
  constexpr int NX = Model::kStates, NP = Model::kParams, NA = NX + NP;
  static_assert(NP == 1 + 1 + 5, "mu, k, five errors");
  Eigen::VectorXd z(NA);
  z << 20.0, s[0].omega1, s[0].omega2, 0.9, 1.1, 0.15, 0.3, 0.985, 1.0 / 1.15, 1.05;
  const Eigen::MatrixXd jac = test::checkedIntervalJacobian(m, d, z, "mhe errors " + what);
  // The first a_x residual: d/db = -1/sigma_ax, no grade in it (the specific force).
  const int b = NX + Model::kErrorParam, gamma = b + 1, c1 = b + 3;
  EXPECT_NEAR(jac(NX, b), -1.0 / settings().shared.sigma_ax, 1e-12) << what;
  EXPECT_NEAR(jac(NX, gamma), 0.0, 1e-12) << what;
  // The grade decelerates: dv_x(end)/dgamma = -(interval length).
  EXPECT_NEAR(jac(kVx, gamma), -d.duration, 0.5 * d.duration) << what;
  if (t1 != 0.0) {
    EXPECT_NE(jac(kOmega1, c1), 0.0) << what;
  }
}

TEST(MheErrors, DerivativesMatchFiniteDifferences) {
  checkDerivatives("zero slip", 0.0, 0.0, 0.0, 0.0);
  checkDerivatives("small slip", -0.02, 0.01, -200.0, 100.0);
  checkDerivatives("front near the peak", -0.12, 0.0, -900.0, 0.0);
  checkDerivatives("rear near the peak", 0.0, 0.1, 0.0, 700.0);
  checkDerivatives("front locked", -1.0, 0.0, -900.0, 0.0);
}

TEST(MheErrors, BoundsRandomWalksAndKnownParameters) {
  const Model m(perWheelModel(), settings());
  constexpr int e = Model::kErrorParam;
  EXPECT_EQ(e, 2);
  EXPECT_DOUBLE_EQ(m.paramLower()(e + 2), 0.8);   // rho
  EXPECT_DOUBLE_EQ(m.paramUpper()(e + 4), 3.0);   // c_2
  EXPECT_DOUBLE_EQ(m.paramLower()(e + 1), -3.0);  // gamma
  MheInterval d;
  d.duration = 0.04;
  EXPECT_NEAR(m.parameterSigma(d)(e + 1), std::sqrt(0.02 * 0.04), 1e-15);
  EXPECT_EQ(m.parameterSigma(d)(e + 3), 0.0);  // a fixed torque scale: no random walk
  const auto known = m.knownParameters();
  EXPECT_FALSE(known[0]);      // mu
  EXPECT_FALSE(known[e + 2]);  // rho estimated
  EXPECT_TRUE(known[e + 3]);   // c_1 fixed
  EXPECT_TRUE(known[e + 4]);
  // With the errors at their nominal values the model is the plain one.
  const MotorcycleMheModel<false, 1> plain(perWheelModel(), settings());
  std::vector<MheSample> s(3);
  for (MheSample& x : s) {
    x.t1 = -300.0;
    x.ax = -2.0;
    x.omega1 = 65.0;
    x.omega2 = 67.0;
  }
  const MheInterval di = m.makeInterval(s, 20.0, 0.0);
  Eigen::Matrix<double, 3, 1> x(20.0, 65.0, 67.0), na, np;
  Eigen::Matrix<double, Model::kParams, 1> pa;
  pa << 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  Eigen::Matrix<double, 2, 1> pp(1.0, 1.0);
  double ra[9], rp[9];
  m.evaluate(x, pa, di, &na, ra);
  plain.evaluate(x, pp, di, &np, rp);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(na(i), np(i));
  for (int i = 0; i < 9; ++i) EXPECT_EQ(ra[i], rp[i]);
}

/// The last estimate of the first 24 s of paper_sawtooth (12 s after its step to
/// lambda = 0.6), with or without the radius and brake-torque errors.
Estimate runWithErrors(bool errors, Estimator* est) {
  const MeasurementLog log = motomu::test::radiusAndBrakeErrorLog(24.0, errors);
  Estimate e;
  for (const Sample& s : log.samples) e = est->update(s);
  return e;
}

TEST(MheErrors, LearnBelowIsAnEkfOptionTheMheRefuses) {
  const auto error = [](const std::string& yaml) {
    try {
      MheOptions::fromConfig(ConfigMap(YAML::Load(yaml), "mhe.yaml"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("{radius_scale: {mode: estimate}}"), "");
  EXPECT_NE(
      error("{radius_scale: {mode: estimate, learn_below: 0.25}}").find("radius_scale.learn_below"),
      std::string::npos);
  EXPECT_NE(error("{grade: {learn_below: 0.5}}").find("grade.learn_below"), std::string::npos);
}

TEST(MheErrors, RadiusAndBrakeGainAreFoundAndMuMaxKept) {
  MheOptions o;
  o.ipopt.budget_ms = 0.0;
  o.radius_scale.mode = AxOffsetMode::kEstimate;
  o.torque_scale.mode = AxOffsetMode::kEstimate;
  MheEstimator clean(perWheelModel(), o), erroneous(perWheelModel(), o);
  const Estimate ec = runWithErrors(false, &clean);
  const Estimate ee = runWithErrors(true, &erroneous);
  ASSERT_TRUE(ee.radius_scale.estimated && ee.torque_scale_front.estimated);
  EXPECT_FALSE(ee.grade.estimated);
  // The errors relative to the error-free run (the simplified model's mismatch is in both),
  // and mu_max where the error-free run puts it (truth 0.821).
  EXPECT_NEAR(ee.radius_scale.value / ec.radius_scale.value, 0.99, 0.002);
  EXPECT_NEAR(ee.torque_scale_front.value / ec.torque_scale_front.value, 1.0 / 1.15, 0.04);
  EXPECT_LT(ee.radius_scale.sigma, 0.002);
  EXPECT_NEAR(ee.mu_max, ec.mu_max, 0.03 * ec.mu_max);
}

}  // namespace
}  // namespace motomu::mhe
