/// @file test_information.cpp
/// The information bound (information.hpp): the recursion against the analytic variance of a
/// linear measurement of mu in white noise, the AD Jacobians of the discrete model against
/// finite differences, a free-rolling log without information ("none"), a braking log with
/// it, and the info_delay_s JSON round trip; the bound with the tyre unknown (its Jacobians,
/// never tighter than the known-tyre bound, equal to it as the stiffness prior vanishes, the
/// carried stiffness, the scheduled stiffness as its truth, the JSON round trip).
#include <gtest/gtest.h>

#include <cmath>

#include "derivative_check.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/harness/information.hpp"
#include "motomu/harness/results.hpp"
#include "motomu/simulation/scenario.hpp"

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

// ---------------------------------------------------------------------------------------------
// The bound with the tyre unknown (k_1, k_2 and optionally b unknown constants of the log).

TEST(InformationJacobians, SlowUnknownsMatchFiniteDifferences) {
  const FrictionModel m = model();
  struct Point {
    double vx, kappa1, kappa2, mu, k1, k2, ax, t1, t2;
  };
  const Point points[] = {{20.0, 0.0, 0.05, 0.9, 1.1, 0.85, 2.0, 0.0, 900.0},      // driving
                          {15.0, -0.12, -0.02, 0.5, 0.8, 1.2, -5.0, -900.0, 0.0},  // past peak
                          {18.0, -0.03, 0.0, 0.7, 1.0, 1.0, -3.0, -400.0, 0.0},    // braking
                          {0.8, -0.3, 0.1, 0.3, 1.3, 0.7, -1.0, -80.0, 40.0}};     // below v_min
  for (const Point& p : points) {
    const OperatingPoint op = m.operatingPoint(p.ax, p.vx);
    const WheelTorques u{p.t1, p.t2};
    const double dt = 1e-3;
    const PlantState<double> x = stateAt(m, p.vx, p.kappa1, p.kappa2);
    const int n = m.substeps(dt, op, p.vx);
    const std::string what = "vx " + std::to_string(p.vx) + " kappa1 " + std::to_string(p.kappa1);
    // z = [x, mu, k1, k2, b] with b = 0.05 (the Jacobians do not depend on b: a_x is linear in
    // it, the dynamics do not see it).
    ModelParameters<double> th = modelParameters(p.mu, p.k1, p.k2);
    th(theta::kAxOffset) = 0.05;
    Eigen::VectorXd z(7);
    z << x, p.mu, p.k1, p.k2, 0.05;
    const auto params = [&](const Eigen::VectorXd& zz) {
      ModelParameters<double> t = modelParameters(zz(3), zz(4), zz(5));
      if (zz.size() > 6) t(theta::kAxOffset) = zz(6);
      return t;
    };
    const auto step = [&](const Eigen::VectorXd& zz) {
      Eigen::VectorXd out(zz.size());
      out << m.step<double>(zz.head<3>(), params(zz), u, op, dt, n), zz.tail(zz.size() - 3);
      return out;
    };
    const auto meas = [&](const Eigen::VectorXd& zz) {
      return Eigen::VectorXd(m.measurement<double>(zz.head<3>(), params(zz), u, op));
    };
    Eigen::Matrix<double, 7, 7> f7;
    Eigen::Matrix<double, 3, 7> h7;
    lineariseWithSlowUnknowns<7>(m, x, th, u, op, dt, n, &f7, &h7);
    test::expectJacobianMatchesDifferences(f7, step, z, "F7 at " + what, 5e-6);
    test::expectJacobianMatchesDifferences(h7, meas, z, "H7 at " + what, 5e-6);
    Eigen::Matrix<double, 6, 6> f6;
    Eigen::Matrix<double, 3, 6> h6;
    lineariseWithSlowUnknowns<6>(m, x, th, u, op, dt, n, &f6, &h6);
    const Eigen::VectorXd z6 = z.head(6);
    test::expectJacobianMatchesDifferences(f6, step, z6, "F6 at " + what, 5e-6);
    test::expectJacobianMatchesDifferences(h6, meas, z6, "H6 at " + what, 5e-6);
    // The known-tyre Jacobians are the first four columns at the same point.
    InformationMatrix f4;
    InformationJacobian h4;
    lineariseFrictionModel(m, x, th, u, op, dt, n, &f4, &h4);
    EXPECT_LT((f4.topLeftCorner<4, 4>() - f6.topLeftCorner<4, 4>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((h4 - h6.leftCols<4>()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

/// A log at 20 m/s whose front slip saws between 0 and kappa_peak (braking ramps of 0.5 s, then
/// 0.5 s free rolling), 1 kHz, truth filled in, friction steps at the given times.
MeasurementLog rampLog(const FrictionModel& m, double kappa_peak, double duration,
                       const std::vector<std::pair<double, double>>& mu_schedule) {
  MeasurementLog log;
  const double vx = 20.0;
  const int n = static_cast<int>(duration * 1000);
  for (int k = 0; k <= n; ++k) {
    const double t = k * 1e-3;
    const double phase = std::fmod(t, 1.0);
    const double kappa1 = phase < 0.5 ? kappa_peak * phase / 0.5 : 0.0;
    const PlantState<double> x = stateAt(m, vx, kappa1, 0.0);
    double mu = mu_schedule.front().second;
    for (const auto& [ts, v] : mu_schedule) {
      if (t >= ts - 1e-9) mu = v;
    }
    const OperatingPoint op0 = m.operatingPoint(0.0, vx);
    const double ax = m.derivative<double>(x, modelParameters(mu), WheelTorques{}, op0)(kVx);
    const WheelLoads<double> fz = m.loads(ax, vx);
    Sample s;
    s.t = t;
    s.omega1 = x(1);
    s.omega2 = x(2);
    s.T1 = -300.0 * kappa1 / kappa_peak;  // the bound's Jacobians do not depend on it
    TruthSample tr;
    tr.vx = vx;
    tr.omega1 = x(1);
    tr.omega2 = x(2);
    tr.fz1 = fz.front;
    tr.fz2 = fz.rear;
    tr.mu_max = mu;
    log.samples.push_back(s);
    log.truth.push_back(tr);
  }
  return log;
}

TEST(UnknownTyre, NeverTighterThanTheKnownTyreBound) {
  const FrictionModel m = model();
  const MeasurementLog log = rampLog(m, -0.06, 6.0, {{0.0, 1.0}, {2.0, 0.6}, {4.0, 0.9}});
  const SensorChannels noise{0.05, 0.05, 0.05};
  const std::vector<double> steps{2.0, 4.0};
  InformationOptions opt;
  opt.stop_at_delay = false;
  const UnknownTyreInformation unknown =
      informationDelaysUnknownTyre(m, log, steps, noise, opt, {}, true);
  ASSERT_EQ(unknown.sigma_mu.size(), log.samples.size());
  const auto known = informationDelays(m, log, steps, noise, opt);
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const std::size_t b = static_cast<std::size_t>(steps[j] * 1000);
    const std::size_t e =
        j + 1 < steps.size() ? static_cast<std::size_t>(steps[j + 1] * 1000) : log.samples.size();
    const InformationTrace tr =
        informationTrace(m, log, b, e, steps[j], log.truth[b].mu_max, noise, opt);
    int looser = 0;
    for (std::size_t i = b; i < e; ++i) {
      // Information can only be lost: sigma with the tyre unknown >= sigma with it known.
      ASSERT_GE(unknown.sigma_mu[i], tr.sigma_mu[i - b] * (1.0 - 1e-9))
          << "t = " << log.samples[i].t;
      if (unknown.sigma_mu[i] > 1.01 * tr.sigma_mu[i - b]) ++looser;
    }
    EXPECT_GT(looser, 10) << "step " << j << ": the unknown tyre must cost some information";
    ASSERT_TRUE(known[j].has_value());
    if (unknown.delay_s[j]) {
      EXPECT_GE(*unknown.delay_s[j], *known[j]);
    }
  }
  // The stiffness is learnt along the log: less uncertain at the second step than the first.
  EXPECT_LT(unknown.sigma_k_at_step[0][0], opt.prior_sigma_k);
  EXPECT_LT(unknown.sigma_k_at_step[1][0], unknown.sigma_k_at_step[0][0]);
  // The braked front tyre tells more about its stiffness than the free-rolling rear one.
  EXPECT_LT(10.0 * unknown.sigma_k_at_step[1][0], unknown.sigma_k_at_step[1][1]);
}

TEST(UnknownTyre, EqualsTheKnownTyreBoundWhenTheStiffnessPriorVanishes) {
  const FrictionModel m = model();
  const MeasurementLog log = rampLog(m, -0.06, 6.0, {{0.0, 1.0}, {2.0, 0.6}, {4.0, 0.9}});
  const SensorChannels noise{0.05, 0.05, 0.05};
  const std::vector<double> steps{2.0, 4.0};
  InformationOptions opt;
  opt.prior_sigma_k = 1e-9;
  const UnknownTyreInformation unknown =
      informationDelaysUnknownTyre(m, log, steps, noise, opt, {}, true);
  const auto known = informationDelays(m, log, steps, noise, opt);
  for (std::size_t j = 0; j < steps.size(); ++j) {
    ASSERT_TRUE(known[j].has_value());
    ASSERT_TRUE(unknown.delay_s[j].has_value());
    EXPECT_NEAR(*unknown.delay_s[j], *known[j], 1e-12) << "step " << j;
    const std::size_t b = static_cast<std::size_t>(steps[j] * 1000);
    InformationOptions all = opt;
    all.stop_at_delay = false;
    const InformationTrace tr =
        informationTrace(m, log, b, b + 500, steps[j], log.truth[b].mu_max, noise, all);
    for (std::size_t i = 0; i < tr.sigma_mu.size(); ++i) {
      ASSERT_NEAR(unknown.sigma_mu[b + i], tr.sigma_mu[i], 1e-6 * tr.sigma_mu[i]) << i;
    }
  }
}

TEST(UnknownTyre, CarryingTheStiffnessAcrossStepsNeverLosesAndTheOffsetCosts) {
  const FrictionModel m = model();
  const MeasurementLog log = rampLog(m, -0.06, 6.0, {{0.0, 1.0}, {2.0, 0.6}, {4.0, 0.9}});
  const SensorChannels noise{0.05, 0.05, 0.05};
  const std::vector<double> steps{2.0, 4.0};
  InformationOptions carried, fresh, offset;
  fresh.carry_slow_unknowns = false;
  offset.unknown_ax_offset = true;
  const auto a = informationDelaysUnknownTyre(m, log, steps, noise, carried, {}, true);
  const auto b = informationDelaysUnknownTyre(m, log, steps, noise, fresh, {}, true);
  const auto c = informationDelaysUnknownTyre(m, log, steps, noise, offset, {}, true);
  for (std::size_t i = 2000; i < log.samples.size(); ++i) {
    ASSERT_LE(a.sigma_mu[i], b.sigma_mu[i] * (1.0 + 1e-9)) << i;
    ASSERT_LE(a.sigma_mu[i], c.sigma_mu[i] * (1.0 + 1e-9)) << i;
  }
  // Restarted at every step, k is as unknown at the second step as at the first.
  EXPECT_NEAR(b.sigma_k_at_step[1][0], a.sigma_k_at_step[0][0], 0.5 * a.sigma_k_at_step[0][0]);
  EXPECT_LT(a.sigma_k_at_step[1][0], b.sigma_k_at_step[1][0]);
  // A random walk of k (a drifting tyre) forgets part of what was learnt: looser than constants.
  InformationOptions walk;
  walk.stiffness_random_walk = 1e-3;
  const auto d = informationDelaysUnknownTyre(m, log, steps, noise, walk, {}, true);
  EXPECT_GT(d.sigma_k_at_step[1][0], 2.0 * a.sigma_k_at_step[1][0]);
  for (std::size_t i = 2000; i < log.samples.size(); ++i) {
    ASSERT_LE(a.sigma_mu[i], d.sigma_mu[i] * (1.0 + 1e-9)) << i;
  }
  // A bad prior is refused.
  InformationOptions bad;
  bad.prior_sigma_k = 0.0;
  EXPECT_THROW(informationDelaysUnknownTyre(m, log, steps, noise, bad), std::invalid_argument);
  bad = InformationOptions{};
  bad.stiffness_random_walk = -1.0;
  EXPECT_THROW(informationDelaysUnknownTyre(m, log, steps, noise, bad), std::invalid_argument);
}

TEST(UnknownTyre, TheScheduledStiffnessIsTheTruthOfK) {
  Scenario sc = Scenario::defaults();
  EXPECT_FALSE(static_cast<bool>(informationStiffness(sc)));
  sc.setTyreScaling("rear", "LKX", 1.1);
  EXPECT_FALSE(static_cast<bool>(informationStiffness(sc)))
      << "a constant scaling is in the model's tyres";
  sc.tyre_schedule = {{0.0, "front", "LKX", 0.8}, {60.0, "front", "LKX", 1.0}};
  const StiffnessTruth k = informationStiffness(sc);
  ASSERT_TRUE(static_cast<bool>(k));
  EXPECT_NEAR(k(30.0)[0], 0.9, 1e-12);
  EXPECT_NEAR(k(90.0)[0], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(k(30.0)[1], 1.0);
}

TEST(InformationDelay, UnknownTyreDelayRoundTripsThroughTheCaseJson) {
  CaseResult r;
  r.ok = true;
  WindowMetrics a;
  a.index = 1;
  a.info_delay_s = 0.01;
  a.info_delay_unknown_tyre_s = 0.0123456789012345;
  r.metrics.windows = {a};
  const CaseResult back = caseResultFromJson(toJson(r));
  EXPECT_EQ(back.metrics.windows[0].info_delay_unknown_tyre_s, a.info_delay_unknown_tyre_s);
  // A shard written before the key existed reads as "none".
  nlohmann::json j = toJson(r);
  j["windows"][0].erase("info_delay_unknown_tyre_s");
  EXPECT_FALSE(caseResultFromJson(j).metrics.windows[0].info_delay_unknown_tyre_s.has_value());
}

}  // namespace
}  // namespace motomu::harness
