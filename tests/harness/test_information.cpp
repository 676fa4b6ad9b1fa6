/// @file test_information.cpp
/// The information bound (information.hpp): the recursion against the analytic variance of a
/// linear measurement of mu in white noise, the AD Jacobians of the discrete model against
/// finite differences, a free-rolling log without information ("none"), a braking log with
/// it, and the info_delay_s JSON round trip.
#include <gtest/gtest.h>

#include <cmath>

#include "derivative_check.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/harness/information.hpp"
#include "motomu/harness/results.hpp"

namespace motomu::harness {
namespace {

TEST(CrbRecursion, LinearMeasurementOfMuInWhiteNoise) {
  // y_k = mu + v_k, v ~ N(0, sigma_y^2), mu constant: sigma^2 = 1 / (1/P0 + n / sigma_y^2),
  // = sigma_y^2 / n for a diffuse prior.
  const double sigma_y = 0.2, prior = 1e4;
  CrbRecursion<1, 1> crb{Eigen::Matrix<double, 1, 1>(prior)};
  for (int n = 1; n <= 400; ++n) {
    crb.update(Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(sigma_y));
    crb.predict(Eigen::Matrix<double, 1, 1>(1.0));
    const double exact = 1.0 / (1.0 / (prior * prior) + n / (sigma_y * sigma_y));
    ASSERT_NEAR(crb.covariance()(0, 0), exact, 1e-9 * exact) << n;
    ASSERT_NEAR(crb.sigma(0), sigma_y / std::sqrt(n), 1e-6 * sigma_y / std::sqrt(n)) << n;
  }
}

TEST(CrbRecursion, UnobservedStateKeepsItsPriorAndMuIsUnaffected) {
  // z = [x, mu], y = mu + v: x gets no information, mu as above.
  CrbRecursion<2, 1> crb{Eigen::Vector2d(3.0, 1e3)};
  Eigen::Matrix<double, 1, 2> h(0.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    crb.update(h, Eigen::Matrix<double, 1, 1>(0.1));
    crb.predict(Eigen::Matrix2d::Identity());
  }
  EXPECT_NEAR(crb.sigma(0), 3.0, 1e-12);
  EXPECT_NEAR(crb.sigma(1), 0.01, 1e-8);
  EXPECT_THROW((CrbRecursion<1, 1>(Eigen::Matrix<double, 1, 1>(0.0))), std::invalid_argument);
}

FrictionModel model() { return FrictionModel(EstimatorModel::defaults(), FrictionModelSettings{}); }

PlantState<double> stateAt(const FrictionModel& m, double vx, double kappa1, double kappa2) {
  const double d = std::max(std::abs(vx), m.vMin());
  return PlantState<double>(vx, (vx + kappa1 * d) / m.radius(Wheel::kFront),
                            (vx + kappa2 * d) / m.radius(Wheel::kRear));
}

TEST(InformationJacobians, MatchFiniteDifferences) {
  const FrictionModel m = model();
  struct Point {
    double vx, kappa1, kappa2, mu, ax, t1, t2;
  };
  const Point points[] = {{20.0, 0.0, 0.05, 0.9, 2.0, 0.0, 900.0},       // driving
                          {15.0, -0.12, -0.02, 0.5, -5.0, -900.0, 0.0},  // braking past peak
                          {25.0, 0.0, 0.0, 1.1, 0.0, 0.0, 0.0},          // free rolling
                          {0.8, -0.3, 0.1, 0.3, -1.0, -80.0, 40.0}};     // below v_min
  for (const Point& p : points) {
    const OperatingPoint op = m.operatingPoint(p.ax, p.vx);
    const WheelTorques u{p.t1, p.t2};
    const double dt = 1e-3;
    const PlantState<double> x = stateAt(m, p.vx, p.kappa1, p.kappa2);
    const int n = m.substeps(dt, op, p.vx);
    InformationMatrix f;
    InformationJacobian h;
    lineariseFrictionModel(m, x, p.mu, u, op, dt, n, &f, &h);
    Eigen::VectorXd z(4);
    z << x, p.mu;
    const auto step = [&](const Eigen::VectorXd& zz) {
      const ModelParameters<double> th = modelParameters(zz(3));
      Eigen::VectorXd out(4);
      out << m.step<double>(zz.head<3>(), th, u, op, dt, n), zz(3);
      return out;
    };
    const auto meas = [&](const Eigen::VectorXd& zz) {
      const ModelParameters<double> th = modelParameters(zz(3));
      return Eigen::VectorXd(m.measurement<double>(zz.head<3>(), th, u, op));
    };
    const std::string what = "vx " + std::to_string(p.vx) + " kappa1 " + std::to_string(p.kappa1);
    test::expectJacobianMatchesDifferences(f, step, z, "F at " + what, 5e-6);
    test::expectJacobianMatchesDifferences(h, meas, z, "H at " + what, 5e-6);
  }
}

/// A log at constant speed with both wheels at the given slips, 1 kHz, truth filled in, one
/// friction step at t = 1 s from mu 1.0 to mu_after.
MeasurementLog syntheticLog(const FrictionModel& m, double kappa1, double kappa2, double mu_after,
                            double duration = 3.0) {
  MeasurementLog log;
  const double vx = 20.0;
  const PlantState<double> x = stateAt(m, vx, kappa1, kappa2);
  const WheelLoads<double> fz = m.loads(0.0, vx);
  for (int k = 0; k <= static_cast<int>(duration * 1000); ++k) {
    Sample s;
    s.t = k * 1e-3;
    s.omega1 = x(1);
    s.omega2 = x(2);
    TruthSample tr;
    tr.vx = vx;
    tr.omega1 = x(1);
    tr.omega2 = x(2);
    tr.fz1 = fz.front;
    tr.fz2 = fz.rear;
    tr.mu_max = s.t < 1.0 ? 1.0 : mu_after;
    log.samples.push_back(s);
    log.truth.push_back(tr);
  }
  return log;
}

TEST(InformationDelay, FreeRollingHasNoInformation) {
  const FrictionModel m = model();
  const MeasurementLog log = syntheticLog(m, 0.0, 0.0, 0.6);
  const auto d = informationDelays(m, log, {1.0}, SensorChannels{0.05, 0.05, 0.05}, {});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_FALSE(d[0].has_value());
  // sigma_CRLB stays at the prior: the free-rolling tyre says nothing about mu_max.
  InformationOptions all;
  all.stop_at_delay = false;
  const InformationTrace tr =
      informationTrace(m, log, 1000, log.samples.size(), 1.0, 0.6, {0.05, 0.05, 0.05}, all);
  EXPECT_GT(tr.sigma_mu.back(), 0.99 * all.prior_sigma_mu);
}

TEST(InformationDelay, BrakingNearThePeakIsInformativeAndNoiseSlowsIt) {
  const FrictionModel m = model();
  const MeasurementLog log = syntheticLog(m, -0.08, 0.0, 0.6);
  const auto quiet = informationDelays(m, log, {1.0}, SensorChannels{0.05, 0.05, 0.05}, {});
  const auto noisy = informationDelays(m, log, {1.0}, SensorChannels{0.5, 0.5, 0.5}, {});
  ASSERT_TRUE(quiet[0].has_value());
  ASSERT_TRUE(noisy[0].has_value());
  EXPECT_GE(*quiet[0], 0.0);
  EXPECT_LT(*quiet[0], 0.5);
  EXPECT_GT(*noisy[0], *quiet[0]);
  // Steps outside the log are not observable.
  const auto out = informationDelays(m, log, {0.0, 1.0, 5.0}, {0.05, 0.05, 0.05}, {});
  EXPECT_FALSE(out[0].has_value());
  EXPECT_TRUE(out[1].has_value());
  EXPECT_FALSE(out[2].has_value());
}

TEST(InformationDelay, RoundTripsThroughTheCaseJson) {
  CaseResult r;
  r.ok = true;
  WindowMetrics a, b;
  a.index = 1;
  a.info_delay_s = 0.123456789012345;
  b.index = 2;
  r.metrics.windows = {a, b};
  const CaseResult back = caseResultFromJson(toJson(r));
  ASSERT_EQ(back.metrics.windows.size(), 2u);
  EXPECT_EQ(back.metrics.windows[0].info_delay_s, a.info_delay_s);
  EXPECT_FALSE(back.metrics.windows[1].info_delay_s.has_value());
}

}  // namespace
}  // namespace motomu::harness
