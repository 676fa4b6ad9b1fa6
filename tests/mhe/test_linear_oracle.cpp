/// @file test_linear_oracle.cpp
/// Oracle: on a linear-Gaussian model the MHE with an EKF-updated arrival cost is the Kalman
/// filter (horizon 1 with either arrival mean; any horizon with the filtered mean).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "motomu/mhe/moving_horizon.hpp"

namespace motomu::mhe {
namespace {

/// x_{k+1} = A x_k + B u_k + w_k,  y_k = C x_k + v_k,  w ~ N(0, diag(q^2)), v ~ N(0, r^2).
/// With kParams = 1 the last state of the "plain" model becomes a window-constant parameter
/// with a random walk sigma_p between windows (the MHE's constant-mu mode).
template <int NP>
struct LinearModel {
  static constexpr int kStates = 2;
  static constexpr int kParams = NP;
  struct Interval {
    double u = 0.0;
    double y = 0.0;
    bool measured = true;
    double scale = 1.0;  ///< sensor gain: y = scale C x (1e200 makes the cost overflow)
  };
  Eigen::Matrix2d a{{1.0, 0.05}, {-0.3, 0.9}};
  Eigen::Vector2d b{0.0, 0.05};
  Eigen::RowVector2d c{1.0, 0.5};
  double c_param = 0.7;  ///< y += c_param p (NP = 1)
  double a_param = 0.2;  ///< x_1 += a_param p per step (NP = 1)
  Eigen::Vector2d q{0.03, 0.05};
  double r = 0.2;
  double q_param = 0.01;

  int residualCount(const Interval& d) const { return d.measured ? 1 : 0; }
  template <class T>
  void evaluate(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, NP, 1>& p,
                const Interval& d, Eigen::Matrix<T, 2, 1>* next, T* res) const {
    *next = a.cast<T>() * x + b.cast<T>() * T(d.u);
    T y_model = T(c(0)) * x(0) + T(c(1)) * x(1);
    if constexpr (NP > 0) {
      (*next)(1) += T(a_param) * p(0);
      y_model += T(c_param) * p(0);
    }
    if (d.measured) res[0] = (T(d.y) - T(d.scale) * y_model) / T(r);
  }
  Eigen::Vector2d processSigma(const Interval&) const { return q; }
  Eigen::Matrix<double, NP, 1> parameterSigma(const Interval&) const {
    return Eigen::Matrix<double, NP, 1>::Constant(q_param);
  }
  Eigen::Vector2d stateLower() const { return Eigen::Vector2d::Constant(-kNoBound); }
  Eigen::Vector2d stateUpper() const { return Eigen::Vector2d::Constant(kNoBound); }
  Eigen::Matrix<double, NP, 1> paramLower() const {
    return Eigen::Matrix<double, NP, 1>::Constant(-kNoBound);
  }
  Eigen::Matrix<double, NP, 1> paramUpper() const {
    return Eigen::Matrix<double, NP, 1>::Constant(kNoBound);
  }
};

/// The Kalman filter on the augmented state [x; p] (predict form: x^-_{k+1} after step k).
template <int NP>
struct Kalman {
  static constexpr int NA = 2 + NP;
  using Vec = Eigen::Matrix<double, NA, 1>;
  using Mat = Eigen::Matrix<double, NA, NA>;
  Vec x;
  Mat p;
  void step(const LinearModel<NP>& m, const typename LinearModel<NP>::Interval& d) {
    Eigen::Matrix<double, 1, NA> h;
    h.template head<2>() = m.c;
    Mat phi = Mat::Identity();
    phi.template topLeftCorner<2, 2>() = m.a;
    Vec bu = Vec::Zero();
    bu.template head<2>() = m.b * d.u;
    Mat q = Mat::Zero();
    q.template topLeftCorner<2, 2>() = m.q.cwiseProduct(m.q).asDiagonal();
    if constexpr (NP > 0) {
      h(2) = m.c_param;
      phi(1, 2) = m.a_param;
      q(2, 2) = m.q_param * m.q_param;
    }
    if (d.measured) {
      const double s = (h * p * h.transpose())(0, 0) + m.r * m.r;
      const Vec k = p * h.transpose() / s;
      x += k * (d.y - (h * x)(0, 0));
      p = (Mat::Identity() - k * h) * p * (Mat::Identity() - k * h).transpose() +
          k * (m.r * m.r) * k.transpose();  // Joseph form
    }
    x = phi * x + bu;
    p = phi * p * phi.transpose() + q;
  }
};

/// Window options solved to 1e-10 (the oracles compare to 1e-6 and tighter).
HorizonOptions tightOptions(int horizon) {
  HorizonOptions o;
  o.horizon = horizon;
  o.ipopt.tol = 1e-10;
  o.ipopt.acceptable_tol = 1e-9;
  o.ipopt.max_iter = 50;
  return o;
}

template <int NP>
void runOracle(int horizon, ArrivalMean mean_mode, int steps, double tol) {
  LinearModel<NP> model;
  HorizonOptions o = tightOptions(horizon);
  o.arrival = ArrivalMode::kEkf;
  o.arrival_mean = mean_mode;
  using MH = MovingHorizon<LinearModel<NP>>;
  typename MH::VecX x0(0.5, -0.2);
  typename MH::VecP p0 = MH::VecP::Constant(0.3);
  typename MH::MatA p_init = MH::MatA::Identity() * 0.5;
  p_init(0, 1) = p_init(1, 0) = 0.1;
  MH mhe(model, o, x0, p0, p_init, MH::MatA::Identity());

  Kalman<NP> kf;
  kf.x.template head<2>() = x0;
  if constexpr (NP > 0) kf.x(2) = p0(0);
  kf.p = p_init;

  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  Eigen::Vector2d x_true(0.0, 0.0);
  double p_true = -0.4;
  for (int k = 0; k < steps; ++k) {
    typename LinearModel<NP>::Interval d;
    d.u = std::sin(0.1 * k) * 3.0;
    d.measured = (k % 7) != 3;  // some missing measurements
    double y = model.c * x_true + model.r * n01(rng);
    if constexpr (NP > 0) y += model.c_param * p_true;
    d.y = y;
    x_true = model.a * x_true + model.b * d.u +
             Eigen::Vector2d(model.q(0) * n01(rng), model.q(1) * n01(rng));
    if constexpr (NP > 0) x_true(1) += model.a_param * p_true;

    const HorizonStep st = mhe.push(d);
    kf.step(model, d);
    ASSERT_EQ(st.status, SolveStatus::kSolved) << st.status_text << " at step " << k;
    ASSERT_LE(st.iterations, 3);  // a QP: one Newton step (plus Ipopt's convergence check)
    ASSERT_FALSE(st.arrival_fallback);
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(mhe.lastNode()(i), kf.x(i), tol) << "state " << i << " step " << k;
    }
    if constexpr (NP > 0) {
      ASSERT_NEAR(mhe.params()(0), kf.x(2), tol) << "param, step " << k;
    }
    // The carried covariance of the last node is the KF covariance (the window keeps p
    // constant, so the KF's last random-walk increment q_p^2 is not in it).
    typename Kalman<NP>::Mat expected = kf.p;
    if constexpr (NP > 0) expected(2, 2) -= model.q_param * model.q_param;
    for (int i = 0; i < Kalman<NP>::NA; ++i) {
      for (int j = 0; j < Kalman<NP>::NA; ++j) {
        ASSERT_NEAR(mhe.lastCovariance()(i, j), expected(i, j), 1e-9) << i << "," << j;
      }
    }
  }
  EXPECT_EQ(mhe.arrivalFallbacks(), 0);
}

TEST(LinearOracle, HorizonOneFilteredArrivalEqualsKalmanFilter) {
  runOracle<0>(1, ArrivalMean::kFiltered, 60, 1e-6);
}

TEST(LinearOracle, HorizonOneSmoothedArrivalEqualsKalmanFilter) {
  runOracle<0>(1, ArrivalMean::kSmoothed, 60, 1e-6);
}

TEST(LinearOracle, LongerHorizonFilteredArrivalEqualsKalmanFilter) {
  runOracle<0>(5, ArrivalMean::kFiltered, 60, 1e-6);
}

TEST(LinearOracle, WindowConstantParameterEqualsAugmentedKalmanFilterAtHorizonOne) {
  runOracle<1>(1, ArrivalMean::kFiltered, 60, 1e-6);
}

/// A frozen window parameter is known: the MHE equals the Kalman filter on x alone with p at
/// its prior mean (x's prior conditioned on it), p never moves, and its variance grows by
/// the random walk alone, uncorrelated with x. Then released, it is estimated again.
void runFrozenOracle(int horizon) {
  LinearModel<1> model;
  HorizonOptions o = tightOptions(horizon);
  using MH = MovingHorizon<LinearModel<1>>;
  const MH::VecX x0(0.5, -0.2);
  const MH::VecP p0 = MH::VecP::Constant(0.3);
  MH::MatA p_init = MH::MatA::Identity() * 0.5;
  p_init(0, 1) = p_init(1, 0) = 0.1;
  p_init(0, 2) = p_init(2, 0) = 0.2;  // x and p correlated a priori
  MH mhe(model, o, x0, p0, p_init, MH::MatA::Identity());
  mhe.freezeParameters(0, 1);
  EXPECT_TRUE(mhe.anyFrozen());

  // KF on x with p = p0 known: input a_param p0 on x_1, offset c_param p0 on y.
  LinearModel<0> plain;
  Kalman<0> kf;
  kf.x = x0;
  const Eigen::Vector2d pxp = p_init.block<2, 1>(0, 2);
  kf.p = p_init.topLeftCorner<2, 2>() - pxp * pxp.transpose() / p_init(2, 2);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 40; ++k) {
    LinearModel<1>::Interval d;
    d.u = std::sin(0.1 * k) * 3.0;
    d.y = 0.8 * std::cos(0.2 * k) + 0.1 * n01(rng) + model.c_param * (-0.4);  // p_true = -0.4
    const HorizonStep st = mhe.push(d);
    ASSERT_EQ(st.status, SolveStatus::kSolved) << st.status_text << " at step " << k;
    LinearModel<0>::Interval dk;
    dk.u = d.u;
    dk.y = d.y - model.c_param * p0(0);
    kf.step(plain, dk);
    kf.x(1) += model.a_param * p0(0);
    ASSERT_DOUBLE_EQ(mhe.params()(0), p0(0)) << "step " << k;
    for (int i = 0; i < 2; ++i) ASSERT_NEAR(mhe.lastNode()(i), kf.x(i), 1e-6) << i << " " << k;
    const int shifts = std::max(0, k + 1 - horizon);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) ASSERT_NEAR(mhe.lastCovariance()(i, j), kf.p(i, j), 1e-9);
      ASSERT_EQ(mhe.lastCovariance()(i, 2), 0.0) << "step " << k;
      if (shifts > 0) {
        ASSERT_EQ(mhe.arrivalCovariance()(i, 2), 0.0) << "step " << k;
      }
    }
    ASSERT_NEAR(mhe.arrivalCovariance()(2, 2),
                p_init(2, 2) + shifts * model.q_param * model.q_param, 1e-12)
        << "step " << k;
  }
  // Released: the data move p towards the truth again.
  mhe.freezeParameters(0, 0);
  for (int k = 0; k < 40; ++k) {
    LinearModel<1>::Interval d;
    d.u = std::sin(0.1 * k) * 3.0;
    d.y = 0.8 * std::cos(0.2 * k) + model.c_param * (-0.4);
    ASSERT_EQ(mhe.push(d).status, SolveStatus::kSolved);
  }
  EXPECT_LT(mhe.params()(0), p0(0) - 0.1);
  EXPECT_THROW(mhe.freezeParameters(0, 2), std::invalid_argument);
  EXPECT_THROW(mhe.freezeParameters(1, 0), std::invalid_argument);
}

TEST(LinearOracle, FrozenParameterEqualsKalmanFilterWithTheParameterKnown) {
  runFrozenOracle(1);
  runFrozenOracle(4);
}

TEST(LinearOracle, SmoothedArrivalDiffersFromKalmanFilterForLongerHorizons) {
  // Guard against a test that cannot fail: with N > 1 the smoothed mean double-counts the
  // window's data, so the oracle must detect a difference there.
  LinearModel<0> model;
  HorizonOptions o = tightOptions(4);
  o.arrival_mean = ArrivalMean::kSmoothed;
  using MH = MovingHorizon<LinearModel<0>>;
  MH mhe(model, o, MH::VecX(0.5, -0.2), MH::VecP(), MH::MatA::Identity() * 0.5,
         MH::MatA::Identity());
  Kalman<0> kf;
  kf.x = Eigen::Vector2d(0.5, -0.2);
  kf.p = Eigen::Matrix2d::Identity() * 0.5;
  double max_diff = 0.0;
  for (int k = 0; k < 30; ++k) {
    LinearModel<0>::Interval d;
    d.u = std::sin(0.1 * k) * 3.0;
    d.y = std::cos(0.3 * k);
    mhe.push(d);
    kf.step(model, d);
    max_diff = std::max(max_diff, (mhe.lastNode() - kf.x).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_diff, 1e-4);
}

TEST(LinearOracle, FailedArrivalUpdateFallsBackToTheFixedWeightAndIsCounted) {
  LinearModel<0> model;
  HorizonOptions o = tightOptions(1);
  using MH = MovingHorizon<LinearModel<0>>;
  const MH::MatA fixed = MH::MatA::Identity() * 3.0;
  MH mhe(model, o, MH::VecX(0.5, -0.2), MH::VecP(), MH::MatA::Identity() * 0.5, fixed);
  LinearModel<0>::Interval d;
  d.y = 0.3;
  ASSERT_EQ(mhe.push(d).status, SolveStatus::kSolved);
  // A sensor gain of 1e200: the cost overflows, the solve fails (the trajectory stays the
  // prediction) and the linearisation for the next arrival update is not finite.
  LinearModel<0>::Interval broken = d;
  broken.scale = 1e200;
  const HorizonStep failed = mhe.push(broken);
  EXPECT_NE(failed.status, SolveStatus::kSolved);
  EXPECT_TRUE(mhe.lastNode().allFinite());
  // The next shift cannot use the EKF update: fixed weight, counted.
  const HorizonStep next = mhe.push(d);
  EXPECT_TRUE(next.arrival_fallback);
  EXPECT_EQ(mhe.arrivalFallbacks(), 1);
  EXPECT_TRUE(mhe.arrivalCovariance().isApprox(fixed));
  EXPECT_EQ(next.status, SolveStatus::kSolved) << next.status_text;
  // ... and the EKF update resumes afterwards.
  const HorizonStep after = mhe.push(d);
  EXPECT_FALSE(after.arrival_fallback);
  EXPECT_EQ(mhe.arrivalFallbacks(), 1);
  EXPECT_FALSE(mhe.arrivalCovariance().isApprox(fixed));
}

TEST(LinearOracle, FixedArrivalWeightIsUsedAsGiven) {
  LinearModel<0> model;
  HorizonOptions o = tightOptions(1);
  o.arrival = ArrivalMode::kFixed;
  using MH = MovingHorizon<LinearModel<0>>;
  // Correlated and unlike both the initial covariance and what the EKF update would give.
  MH::MatA fixed;
  fixed << 2.0, 0.6, 0.6, 0.8;
  MH mhe(model, o, MH::VecX(0.0, 0.0), MH::VecP(), MH::MatA::Identity() * 0.5, fixed);
  // Hand solution. Horizon 1: the window is node x0 (arrival cost, mean a, covariance P) and
  // x1 = A x0 + B u + w. w is free, so w = 0 and the cost 1/2 |x0 - a|^2_{P^-1} +
  // 1/2 ((y - C x0)/r)^2 is minimised by the Kalman update
  //   x0* = a + P C^T (C P C^T + r^2)^-1 (y - C a),  last node x1* = A x0* + B u;
  // the shift moves the arrival mean to x1* and keeps P = fixed.
  Eigen::Vector2d mean(0.0, 0.0);
  for (int k = 0; k < 6; ++k) {
    LinearModel<0>::Interval d;
    d.y = 1.0 + 0.2 * k;
    d.u = std::sin(0.7 * k);
    const HorizonStep st = mhe.push(d);
    ASSERT_EQ(st.status, SolveStatus::kSolved) << st.status_text;
    const double s = (model.c * fixed * model.c.transpose())(0, 0) + model.r * model.r;
    const Eigen::Vector2d gain = fixed * model.c.transpose() / s;
    const Eigen::Vector2d x0 = mean + gain * (d.y - (model.c * mean)(0, 0));
    const Eigen::Vector2d x1 = model.a * x0 + model.b * d.u;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(mhe.lastNode()(i), x1(i), 1e-7) << i << " step " << k;
    EXPECT_TRUE(mhe.arrivalCovariance().isApprox(fixed));
    mean = x1;
  }
  EXPECT_EQ(mhe.arrivalFallbacks(), 0);
}

/// solveUninformed's likelihood ratio J_0 - J_1: on a linear-Gaussian model whose arrival cost
/// is the exact prior (EKF arrival with the filtered mean, the truth drawn from the initial
/// prior), the state component's prior agrees with the data as the model says, and
/// 2 (J_0 - J_1) is chi^2 with one degree of freedom: mean 1. After the true component jumps
/// by 40 of its process sigmas, the ratio is large.
TEST(LinearOracle, UninformedResolveGivesTheChiSquareLikelihoodRatio) {
  LinearModel<0> model;
  HorizonOptions o = tightOptions(3);
  using MH = MovingHorizon<LinearModel<0>>;
  const MH::MatA p_init = MH::MatA::Identity() * 0.5;
  const Eigen::Matrix2d l_init = Eigen::LLT<Eigen::Matrix2d>(p_init).matrixL();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  double sum = 0.0;
  int count = 0;
  for (int run = 0; run < 40; ++run) {
    MH mhe(model, o, MH::VecX(0.0, 0.0), MH::VecP(), p_init, MH::MatA::Identity());
    Eigen::Vector2d x_true = l_init * Eigen::Vector2d(n01(rng), n01(rng));
    const bool jump = run == 0;
    double ratio_after_jump = 0.0;
    for (int k = 0; k < 12; ++k) {
      if (jump && k == 8) x_true(1) += 40.0 * model.q(1);
      LinearModel<0>::Interval d;
      d.u = std::sin(0.3 * k + run);
      d.y = model.c * x_true + model.r * n01(rng);
      x_true = model.a * x_true + model.b * d.u +
               Eigen::Vector2d(model.q(0) * n01(rng), model.q(1) * n01(rng));
      ASSERT_EQ(mhe.push(d).status, SolveStatus::kSolved);
      const auto alt = mhe.solveUninformed(1, -5.0);  // the start does not matter for a QP
      ASSERT_EQ(alt.status, SolveStatus::kSolved) << "run " << run << " step " << k;
      const double ratio = mhe.lastObjective() - alt.objective;
      ASSERT_GE(ratio, -1e-8) << "run " << run << " step " << k;
      if (!jump && k >= o.horizon) {
        sum += 2.0 * ratio;
        ++count;
      }
      if (jump && k >= 8) ratio_after_jump = std::max(ratio_after_jump, ratio);
    }
    if (jump) {
      EXPECT_GT(ratio_after_jump, 10.0);
    }
  }
  EXPECT_NEAR(sum / count, 1.0, 0.25) << count << " ratios";
  EXPECT_THROW(MH(model, o, MH::VecX(0.0, 0.0), MH::VecP(), p_init, MH::MatA::Identity())
                   .solveUninformed(2, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace motomu::mhe
