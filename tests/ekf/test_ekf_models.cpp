/// @file test_ekf_models.cpp
/// The EKF process/measurement models: AD Jacobians of the discrete (RK4) map and of the
/// measurement against central finite differences at nominal points, zero slip, near standstill
/// and wheel lock; model consistency with the shared planar dynamics; the RK4 sub-step rule
/// keeps the discrete slip mode stable where plain RK4 / Euler at 1 kHz are not.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "default_model.hpp"
#include "derivative_check.hpp"
#include "motomu/core/config.hpp"
#include "motomu/ekf/ekf_core.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::ekf {
namespace {

using test_support::defaultModel;

const FrictionModel& friction() {
  static const FrictionModel f(defaultModel(), FrictionModelSettings{});
  return f;
}

struct Point {
  std::string name;
  double vx, kappa1, kappa2, mu, t1, t2, ax_prev;
};

// Nominal driving / braking, zero slip, near standstill (below v_min), locked wheel.
const Point kPoints[] = {
    {"drive", 20.0, 0.0, 0.06, 1.1, 0.0, 400.0, 3.0},
    {"brake", 18.0, -0.08, 0.0, 0.9, -500.0, 0.0, -5.0},
    {"zero_slip", 15.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0},
    {"near_standstill", 0.4, -0.02, 0.03, 0.8, -20.0, 30.0, 0.5},
    {"low_speed", 1.6, 0.01, 0.02, 0.6, 0.0, 40.0, 0.2},
    {"front_locked", 12.0, -1.0, 0.0, 0.7, -900.0, 0.0, -6.0},
    {"rear_spinning", 10.0, 0.0, 0.6, 0.5, 0.0, 600.0, 2.0},
    {"low_mu_peak", 20.0, -0.15, 0.12, 0.3, -300.0, 200.0, 0.0},
};

ModelInput inputFor(const Point& p, double dt, const EstimatorModel& m) {
  ModelInput u;
  u.dt = dt;
  u.torques = {p.t1, p.t2};
  u.op = friction().operatingPoint(loadsFromAcceleration(m.bike, p.ax_prev));
  return u;
}

double omegaFor(double vx, double kappa, double r, double v_min) {
  // kappa = (omega r - v) / max(|v|, v_min)  =>  omega = (v + kappa max(|v|, v_min)) / r
  return (vx + kappa * std::max(std::abs(vx), v_min)) / r;
}

template <int N, int M, class Fn>
void expectJacobianMatches(const Fn& g, const Eigen::Matrix<double, N, 1>& x,
                           const std::string& what) {
  Eigen::Matrix<double, M, 1> value;
  Eigen::Matrix<double, M, N> jac;
  valueAndJacobian<N, M>(g, x, &value, &jac);
  const Eigen::Matrix<double, M, 1> direct = g(x);
  EXPECT_LT((value - direct).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + direct.cwiseAbs().maxCoeff()))
      << what;
  const auto g_dynamic = [&](const Eigen::VectorXd& v) {
    const Eigen::Matrix<double, N, 1> xv = v;
    return Eigen::VectorXd(g(xv));
  };
  test::expectJacobianMatchesDifferences(jac, g_dynamic, Eigen::VectorXd(x), what);
}

TEST(EkfModels, JointJacobiansMatchFiniteDifferences) {
  const JointModel jm(friction());
  for (const Point& p : kPoints) {
    ModelInput u = inputFor(p, 1e-3, defaultModel());
    u.substeps = rk4Substeps(u.dt, jm.slipRate(u, p.vx), 2.0, 64);
    JointModel::StateT<double> x;
    x << p.vx, omegaFor(p.vx, p.kappa1, defaultModel().bike.radius_front, defaultModel().v_min),
        omegaFor(p.vx, p.kappa2, defaultModel().bike.radius_rear, defaultModel().v_min), p.mu;
    expectJacobianMatches<4, 4>([&](const auto& s) { return jm.transition(s, u); }, x,
                                p.name + " transition");
    expectJacobianMatches<4, 3>([&](const auto& s) { return jm.measurement(s, u); }, x,
                                p.name + " measurement");
  }
}

TEST(EkfModels, SingleWheelJacobiansMatchFiniteDifferences) {
  for (Wheel w : {Wheel::kFront, Wheel::kRear}) {
    const SingleWheelModel sm(friction(), w);
    for (const Point& p : kPoints) {
      ModelInput u = inputFor(p, 1e-3, defaultModel());
      u.substeps = rk4Substeps(u.dt, sm.slipRate(u, p.vx), 2.0, 64);
      const double kappa = w == Wheel::kFront ? p.kappa1 : p.kappa2;
      SingleWheelModel::StateT<double> x;
      x << p.vx, omegaFor(p.vx, kappa, sm.radius(), defaultModel().v_min), p.mu;
      const std::string tag = p.name + (w == Wheel::kFront ? " front" : " rear");
      expectJacobianMatches<3, 3>([&](const auto& s) { return sm.transition(s, u); }, x,
                                  tag + " transition");
      expectJacobianMatches<3, 2>([&](const auto& s) { return sm.measurement(s, u); }, x,
                                  tag + " measurement");
    }
  }
}

TEST(EkfModels, MeasuredAccelerationIsPlanarDynamics) {
  // a_x of the joint model equals planarDynamics with the simplified MF; the single-wheel
  // model sets the other wheel's force to zero, so at a free-rolling other wheel both agree.
  const JointModel jm(friction());
  const SingleWheelModel rear(friction(), Wheel::kRear, /*free_wheel_inertia=*/false);
  const SingleWheelModel rear_inertia(friction(), Wheel::kRear, /*free_wheel_inertia=*/true);
  const Point p = kPoints[0];
  const ModelInput u = inputFor(p, 1e-3, defaultModel());
  const double w1 = p.vx / defaultModel().bike.radius_front;
  const double w2 = omegaFor(p.vx, p.kappa2, defaultModel().bike.radius_rear, defaultModel().v_min);
  JointModel::StateT<double> xj;
  xj << p.vx, w1, w2, p.mu;
  SingleWheelModel::StateT<double> xs;
  xs << p.vx, w2, p.mu;
  const double fx2 = defaultModel().rear.fx(u.op.fz.rear, p.kappa2, p.mu);
  const double res = resistiveForce(defaultModel().bike, p.vx);
  const double ax_expected = (fx2 - res) / defaultModel().bike.mass;
  EXPECT_NEAR(jm.measurement(xj, u)(joint::kAx), ax_expected, 1e-9);
  EXPECT_NEAR(rear.measurement(xs, u)(wheel::kAx), ax_expected, 1e-9);
  // With the free-rolling front wheel's inertia: (F_x2 - F_res) / (m + I_1 / r_1^2).
  const BikeParameters& b = defaultModel().bike;
  const double m_eff = b.mass + b.inertia_front / (b.radius_front * b.radius_front);
  EXPECT_NEAR(rear_inertia.measurement(xs, u)(wheel::kAx), (fx2 - res) / m_eff, 1e-9);
  EXPECT_NEAR(rear_inertia.derivative(xs, u)(wheel::kVx), (fx2 - res) / m_eff, 1e-9);
  const double dw2 =
      (p.t2 - defaultModel().bike.radius_rear * fx2) / defaultModel().bike.inertia_rear;
  EXPECT_NEAR(jm.derivative(xj, u)(joint::kOmega2), dw2, 1e-9);
  EXPECT_NEAR(rear.derivative(xs, u)(wheel::kOmega), dw2, 1e-9);
  EXPECT_EQ(jm.derivative(xj, u)(joint::kMu), 0.0);
  // Both wheels rolling freely (zero slip): no tyre force, a_x is the resistance alone; the
  // rear wheel's drive slip adds the tyre force F_x2 (the drive point's slip is positive).
  JointModel::StateT<double> rolling = xj;
  rolling(joint::kOmega2) = p.vx / defaultModel().bike.radius_rear;
  const double ax_rolling = jm.measurement(rolling, u)(joint::kAx);
  EXPECT_NEAR(ax_rolling, -res / defaultModel().bike.mass, 1e-9);
  EXPECT_GT(jm.measurement(xj, u)(joint::kAx), ax_rolling + 0.5);
}

/// Spectral radius of the discrete Jacobian of the joint model's motion states (v_x, omega_1,
/// omega_2; mu_max is a constant with eigenvalue 1) at zero slip and speed v, heavy braking loads.
double spectralRadius(const JointModel& jm, double v, double dt, int substeps, bool euler = false) {
  Point p{"", v, 0.0, 0.0, 1.0, -600.0, 0.0, -8.0};  // heavy braking loads the front tyre
  ModelInput u = inputFor(p, dt, defaultModel());
  u.substeps = substeps;
  JointModel::StateT<double> x;
  x << v, v / defaultModel().bike.radius_front, v / defaultModel().bike.radius_rear, 1.0;
  Eigen::Matrix4d f;
  JointModel::StateT<double> value;
  if (euler) {
    Eigen::Matrix4d a;
    valueAndJacobian<4, 4>([&](const auto& s) { return jm.derivative(s, u); }, x, &value, &a);
    f = Eigen::Matrix4d::Identity() + dt * a;
  } else {
    valueAndJacobian<4, 4>([&](const auto& s) { return jm.transition(s, u); }, x, &value, &f);
  }
  const Eigen::Matrix3d motion = f.topLeftCorner<3, 3>();
  return motion.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(EkfModels, SubstepRuleKeepsTheSlipModeStableDownToStandstill) {
  const JointModel jm(friction());
  const double dt = 1e-3;
  // The sub-step rule: stable (spectral radius <= 1) at every speed, down to standstill.
  for (double v : {0.0, 0.3, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 40.0}) {
    Point p{"", v, 0.0, 0.0, 1.0, -600.0, 0.0, -8.0};
    const ModelInput u = inputFor(p, dt, defaultModel());
    const int n = rk4Substeps(dt, jm.slipRate(u, v), 2.0, 64);
    EXPECT_LE(spectralRadius(jm, v, dt, n), 1.0) << "v = " << v << " n = " << n;
  }
  // Without sub-steps, single RK4 and explicit Euler at 1 kHz break at low speed (the limits
  // quoted in docs/ekf.md): both unstable at 1 m/s, both stable at 20 m/s.
  EXPECT_GT(spectralRadius(jm, 1.0, dt, 1), 1.0);
  EXPECT_GT(spectralRadius(jm, 1.0, dt, 1, true), 1.0);
  EXPECT_LT(spectralRadius(jm, 20.0, dt, 1), 1.0);
  EXPECT_LT(spectralRadius(jm, 20.0, dt, 1, true), 1.0);
}

TEST(EkfModels, SubstepCountFollowsTheSlipRate) {
  EXPECT_EQ(rk4Substeps(1e-3, 100.0, 2.0, 16), 1);
  EXPECT_EQ(rk4Substeps(1e-3, 2000.0, 2.0, 16), 1);
  EXPECT_EQ(rk4Substeps(1e-3, 2001.0, 2.0, 16), 2);
  EXPECT_EQ(rk4Substeps(1e-3, 1e6, 2.0, 16), 16);
  EXPECT_EQ(rk4Substeps(0.0, 1e6, 2.0, 16), 1);
  const JointModel jm(friction());
  Point p{"", 20.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  const ModelInput u = inputFor(p, 1e-3, defaultModel());
  // lambda = r^2 K_x / (I v): halving the speed doubles it; below v_min it saturates.
  EXPECT_NEAR(jm.slipRate(u, 10.0), 2.0 * jm.slipRate(u, 20.0), 1e-9);
  EXPECT_EQ(jm.slipRate(u, 0.2), jm.slipRate(u, defaultModel().v_min));
}

}  // namespace
}  // namespace motomu::ekf
