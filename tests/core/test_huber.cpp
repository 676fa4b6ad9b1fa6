/// The one Huber loss (core/huber.hpp): value, derivatives against finite differences, the IRLS
/// weight and the rooted residual.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "derivative_check.hpp"
#include "motomu/core/huber.hpp"

namespace motomu {
namespace {

/// A scalar function r -> f(r) as R^1 -> R^1 for the finite-difference checker.
template <class F>
auto scalarMap(F f) {
  return [f](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, f(x(0))); };
}

TEST(Huber, ValueIsQuadraticInsideAndLinearBeyond) {
  const HuberLoss h{0.5};
  EXPECT_TRUE(h.active());
  EXPECT_DOUBLE_EQ(h.value(0.3), 0.5 * 0.09);
  EXPECT_DOUBLE_EQ(h.value(-0.5), 0.125);             // at the threshold: inside
  EXPECT_DOUBLE_EQ(h.value(2.0), 0.5 * 2.0 - 0.125);  // delta |r| - delta^2 / 2
  EXPECT_DOUBLE_EQ(h.value(-2.0), 0.875);
  const HuberLoss square{0.0};
  EXPECT_FALSE(square.active());
  EXPECT_DOUBLE_EQ(square.value(3.0), 4.5);
  EXPECT_DOUBLE_EQ(square.derivative(-3.0), -3.0);
  EXPECT_DOUBLE_EQ(square.secondDerivative(30.0), 1.0);
  EXPECT_DOUBLE_EQ(square.weight(30.0), 1.0);
  EXPECT_DOUBLE_EQ(square.root(-3.0), -3.0);
}

TEST(Huber, ValueAndSlopeAreContinuousAtTheThreshold) {
  const HuberLoss h{0.8};
  for (double sign : {-1.0, 1.0}) {
    const double in = sign * 0.8 * (1 - 1e-12), out = sign * 0.8 * (1 + 1e-12);
    EXPECT_NEAR(h.value(in), h.value(out), 1e-11);
    EXPECT_NEAR(h.derivative(in), h.derivative(out), 1e-11);
    EXPECT_NEAR(h.root(in), h.root(out), 1e-11);
  }
}

TEST(Huber, DerivativesMatchFiniteDifferences) {
  for (double delta : {0.0, 0.7, 2.5}) {
    const HuberLoss h{delta};
    // Points on both sides of the threshold, none within the differences' step of it.
    for (double r : {-4.1, -1.3, -0.45, -0.02, 0.0, 0.3, 0.69, 0.71, 1.9, 6.0}) {
      const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, r);
      const std::string at = "delta " + std::to_string(delta) + ", r " + std::to_string(r);
      test::expectJacobianMatchesDifferences(Eigen::MatrixXd::Constant(1, 1, h.derivative(r)),
                                             scalarMap([&h](double v) { return h.value(v); }), x,
                                             "rho' " + at);
      test::expectJacobianMatchesDifferences(Eigen::MatrixXd::Constant(1, 1, h.secondDerivative(r)),
                                             scalarMap([&h](double v) { return h.derivative(v); }),
                                             x, "rho'' " + at);
      test::expectJacobianMatchesDifferences(Eigen::MatrixXd::Constant(1, 1, h.rootDerivative(r)),
                                             scalarMap([&h](double v) { return h.root(v); }), x,
                                             "dt/dr " + at);
    }
  }
}

TEST(Huber, WeightAndRootAgreeWithTheValue) {
  const HuberLoss h{1.2};
  for (double r : {-7.0, -1.2, -0.4, 0.5, 1.3, 9.0}) {
    EXPECT_NEAR(h.weight(r) * r, h.derivative(r), 1e-15) << r;         // IRLS weight rho'(r) / r
    EXPECT_NEAR(0.5 * h.root(r) * h.root(r), h.value(r), 1e-12) << r;  // t^2 / 2 = rho
    EXPECT_EQ(std::signbit(h.root(r)), std::signbit(r)) << r;
  }
  EXPECT_DOUBLE_EQ(h.weight(6.0), 0.2);  // delta / |r|
  EXPECT_DOUBLE_EQ(h.secondDerivative(6.0), 0.0);
}

}  // namespace
}  // namespace motomu
