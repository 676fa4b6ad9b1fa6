/// @file test_ekf_core.cpp
/// Oracle for the generic EKF core: on a linear model the EKF step must equal the textbook
/// Kalman-filter step (Simon 2006, eqs. 5.19) to 1e-12, and the row dropping / gating / gain
/// masking must equal a textbook step on the reduced model.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "derivative_check.hpp"
#include "motomu/core/integration.hpp"
#include "motomu/ekf/ekf_core.hpp"

namespace motomu::ekf {
namespace {

constexpr int kN = 4;
constexpr int kM = 3;
using Mat = Eigen::Matrix<double, kN, kN>;
using Vec = Eigen::Matrix<double, kN, 1>;
using MatH = Eigen::Matrix<double, kM, kN>;
using VecM = Eigen::Matrix<double, kM, 1>;
using MatR = Eigen::Matrix<double, kM, kM>;

/// x_k = F x_{k-1} + B u,  y_k = H x_k + D u.
struct LinearModel {
  static constexpr int kStates = kN;
  static constexpr int kMeasurements = kM;
  struct Input {
    double u = 0.0;
  };
  Mat f;
  Vec b;
  MatH h;
  VecM d;

  template <class T>
  Eigen::Matrix<T, kN, 1> transition(const Eigen::Matrix<T, kN, 1>& x, const Input& in) const {
    Eigen::Matrix<T, kN, 1> out;
    for (int i = 0; i < kN; ++i) {
      out(i) = T(b(i) * in.u);
      for (int j = 0; j < kN; ++j) out(i) += T(f(i, j)) * x(j);
    }
    return out;
  }
  template <class T>
  Eigen::Matrix<T, kM, 1> measurement(const Eigen::Matrix<T, kN, 1>& x, const Input& in) const {
    Eigen::Matrix<T, kM, 1> out;
    for (int i = 0; i < kM; ++i) {
      out(i) = T(d(i) * in.u);
      for (int j = 0; j < kN; ++j) out(i) += T(h(i, j)) * x(j);
    }
    return out;
  }
};

Mat randomSpd(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Mat a;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) a(i, j) = n(rng);
  return scale * (a * a.transpose() + 0.5 * Mat::Identity());
}

struct Fixture {
  LinearModel model;
  Mat p0, q;
  MatR r;
  Vec x0;
  LinearModel::Input u{0.7};
  VecM y;
};

Fixture makeFixture(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Fixture fx;
  for (int i = 0; i < kN; ++i) {
    fx.x0(i) = n(rng);
    fx.model.b(i) = n(rng);
    for (int j = 0; j < kN; ++j) fx.model.f(i, j) = 0.3 * n(rng) + (i == j ? 0.9 : 0.0);
  }
  for (int i = 0; i < kM; ++i) {
    fx.model.d(i) = n(rng);
    fx.y(i) = n(rng);
    for (int j = 0; j < kN; ++j) fx.model.h(i, j) = n(rng);
  }
  fx.p0 = randomSpd(rng, 0.5);
  fx.q = randomSpd(rng, 0.01);
  Eigen::Matrix<double, kM, kM> a;
  for (int i = 0; i < kM; ++i)
    for (int j = 0; j < kM; ++j) a(i, j) = n(rng);
  fx.r = 0.2 * (a * a.transpose()) + 0.1 * MatR::Identity();
  return fx;
}

/// Textbook Kalman filter step, Simon (2006) eq. 5.19, written out literally with inverses.
template <int M>
void textbookStep(const Mat& f, const Vec& bu, const Eigen::Matrix<double, M, kN>& h,
                  const Eigen::Matrix<double, M, 1>& du, const Mat& q,
                  const Eigen::Matrix<double, M, M>& r, const Eigen::Matrix<double, M, 1>& y,
                  Vec* x, Mat* p) {
  const Vec xm = f * *x + bu;
  const Mat pm = f * *p * f.transpose() + q;
  const Eigen::Matrix<double, kN, M> k =
      pm * h.transpose() * (h * pm * h.transpose() + r).inverse();
  *x = xm + k * (y - h * xm - du);
  const Mat a = Mat::Identity() - k * h;
  *p = a * pm * a.transpose() + k * r * k.transpose();
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(EkfCoreOracle, LinearModelEqualsTextbookKalmanStep) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Fixture fx = makeFixture(seed);
    ExtendedKalmanFilter<LinearModel> ekf;
    ekf.x = fx.x0;
    ekf.P = fx.p0;
    Vec x = fx.x0;
    Mat p = fx.p0;
    // Several consecutive steps: errors must not accumulate beyond round-off.
    for (int step = 0; step < 5; ++step) {
      ekf.predict(fx.model, fx.u, fx.q);
      const UpdateReport rep = ekf.update(fx.model, fx.u, fx.y, fx.r, 0.0, Vec::Ones());
      EXPECT_TRUE(rep.ok);
      EXPECT_EQ(rep.used, 0b111u);
      textbookStep<kM>(fx.model.f, fx.model.b * fx.u.u, fx.model.h, fx.model.d * fx.u.u, fx.q, fx.r,
                       fx.y, &x, &p);
      p = 0.5 * (p + p.transpose()).eval();
      EXPECT_LT(relErr(ekf.x, x), 1e-12) << "seed " << seed << " step " << step;
      EXPECT_LT(relErr(ekf.P, p), 1e-12) << "seed " << seed << " step " << step;
    }
  }
}

TEST(EkfCoreOracle, MissingRowEqualsReducedTextbookStep) {
  const Fixture fx = makeFixture(7);
  VecM y = fx.y;
  y(1) = std::numeric_limits<double>::quiet_NaN();
  ExtendedKalmanFilter<LinearModel> ekf;
  ekf.x = fx.x0;
  ekf.P = fx.p0;
  ekf.predict(fx.model, fx.u, fx.q);
  const UpdateReport rep = ekf.update(fx.model, fx.u, y, fx.r, 0.0, Vec::Ones());
  EXPECT_EQ(rep.missing, 0b010u);
  EXPECT_EQ(rep.used, 0b101u);
  EXPECT_EQ(rep.gated, 0u);

  Eigen::Matrix<double, 2, kN> h;
  h << fx.model.h.row(0), fx.model.h.row(2);
  Eigen::Vector2d d(fx.model.d(0), fx.model.d(2)), yr(fx.y(0), fx.y(2));
  Eigen::Matrix2d r;
  r << fx.r(0, 0), fx.r(0, 2), fx.r(2, 0), fx.r(2, 2);
  Vec x = fx.x0;
  Mat p = fx.p0;
  textbookStep<2>(fx.model.f, fx.model.b * fx.u.u, h, d * fx.u.u, fx.q, r, yr, &x, &p);
  EXPECT_LT(relErr(ekf.x, x), 1e-12);
  EXPECT_LT(relErr(ekf.P, p), 1e-12);
}

TEST(EkfCoreOracle, InfAndOutlierRowsAreGated) {
  const Fixture fx = makeFixture(11);
  VecM y = fx.y;
  y(0) = std::numeric_limits<double>::infinity();
  y(2) = 1e9;
  ExtendedKalmanFilter<LinearModel> ekf;
  ekf.x = fx.x0;
  ekf.P = fx.p0;
  ekf.predict(fx.model, fx.u, fx.q);
  const UpdateReport rep = ekf.update(fx.model, fx.u, y, fx.r, 9.0, Vec::Ones());
  EXPECT_EQ(rep.gated, 0b101u);
  EXPECT_EQ(rep.used, 0b010u);
  EXPECT_TRUE(ekf.x.allFinite());
  EXPECT_TRUE(ekf.P.allFinite());

  // Same as a textbook update with row 1 only.
  Vec x = fx.x0;
  Mat p = fx.p0;
  Eigen::Matrix<double, 1, kN> h = fx.model.h.row(1);
  Eigen::Matrix<double, 1, 1> d, r, yr;
  d << fx.model.d(1);
  r << fx.r(1, 1);
  yr << fx.y(1);
  textbookStep<1>(fx.model.f, fx.model.b * fx.u.u, h, d * fx.u.u, fx.q, r, yr, &x, &p);
  EXPECT_LT(relErr(ekf.x, x), 1e-12);
  EXPECT_LT(relErr(ekf.P, p), 1e-12);
}

TEST(EkfCoreOracle, GainMaskKeepsStateAndJosephCovarianceIsExact) {
  const Fixture fx = makeFixture(5);
  ExtendedKalmanFilter<LinearModel> ekf;
  ekf.x = fx.x0;
  ekf.P = fx.p0;
  ekf.predict(fx.model, fx.u, fx.q);
  const Vec xm = ekf.x;
  const Mat pm = ekf.P;
  Vec mask = Vec::Ones();
  mask(3) = 0.0;
  ekf.update(fx.model, fx.u, fx.y, fx.r, 0.0, mask);
  EXPECT_EQ(ekf.x(3), xm(3));
  // Joseph form with the masked (suboptimal) gain: P = (I-KH) P (I-KH)^T + K R K^T.
  Eigen::Matrix<double, kN, kM> k =
      pm * fx.model.h.transpose() * (fx.model.h * pm * fx.model.h.transpose() + fx.r).inverse();
  k.row(3).setZero();
  const Mat a = Mat::Identity() - k * fx.model.h;
  const Mat p = a * pm * a.transpose() + k * fx.r * k.transpose();
  EXPECT_LT(relErr(ekf.P, p), 1e-12);
  EXPECT_LT(relErr(ekf.x, xm + k * (fx.y - fx.model.h * xm - fx.model.d * fx.u.u)), 1e-12);
  // The masked state's variance is unchanged only through its correlations: stays positive.
  EXPECT_GT(ekf.P(3, 3), 0.0);
  EXPECT_EQ(Eigen::LLT<Mat>(ekf.P).info(), Eigen::Success);
}

TEST(EkfCoreOracle, GateAcceptsInnovationInsideThreshold) {
  const Fixture fx = makeFixture(3);
  ExtendedKalmanFilter<LinearModel> ekf;
  ekf.x = fx.x0;
  ekf.P = fx.p0;
  ekf.predict(fx.model, fx.u, fx.q);
  // Put measurement 0 exactly at 2 sigma of its innovation: accepted by a 9 (3-sigma) gate,
  // rejected by a 1 (1-sigma) gate.
  Eigen::Matrix<double, kM, 1> yhat = fx.model.h * ekf.x + fx.model.d * fx.u.u;
  const double s00 = fx.model.h.row(0) * ekf.P * fx.model.h.row(0).transpose() + fx.r(0, 0);
  VecM y = yhat;
  y(0) += 2.0 * std::sqrt(s00);
  ExtendedKalmanFilter<LinearModel> a = ekf, b = ekf;
  EXPECT_EQ(a.update(fx.model, fx.u, y, fx.r, 9.0, Vec::Ones()).gated, 0u);
  EXPECT_EQ(b.update(fx.model, fx.u, y, fx.r, 1.0, Vec::Ones()).gated, 0b001u);
}

TEST(EkfCoreOracle, AutoDiffJacobianOfRk4MatchesFiniteDifferences) {
  // xdot = [x1; -sin(x0) - 0.3 x1]: pendulum; RK4 map Jacobian vs central differences.
  auto rhs = [](const auto& x) {
    using std::sin;
    using T = typename std::decay_t<decltype(x)>::Scalar;
    Eigen::Matrix<T, 2, 1> d;
    d << x(1), -sin(x(0)) - T(0.3) * x(1);
    return d;
  };
  auto step = [&](const auto& x) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    return motomu::rungeKutta4(rhs, Eigen::Matrix<T, 2, 1>(x), 0.05, 3);
  };
  Eigen::Vector2d x(0.8, -0.4), v;
  Eigen::Matrix2d j;
  valueAndJacobian<2, 2>(step, x, &v, &j);
  EXPECT_LT((v - step(x)).norm(), 1e-15);
  const auto step_dynamic = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(step(Eigen::Vector2d(v)));
  };
  test::expectJacobianMatchesDifferences(j, step_dynamic, x, "rk4 step", 1e-8);
}

}  // namespace
}  // namespace motomu::ekf
