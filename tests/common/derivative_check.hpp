#pragma once
/// @file derivative_check.hpp
/// Exact (AD) Jacobians against central finite differences, for every test that checks a
/// derivative: column c of J is (g(x + h e_c) - g(x - h e_c)) / 2h, h = step max(1, |x_c|).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

namespace motomu::test {

/// Central differences of g: R^N -> R^M at x with one step per component:
/// column c = (g(x + h_c e_c) - g(x - h_c e_c)) / 2 h_c.
template <class Fn>
Eigen::MatrixXd centralDifferences(const Fn& g, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& steps) {
  const Eigen::VectorXd g0 = g(x);
  Eigen::MatrixXd j(g0.size(), x.size());
  for (int c = 0; c < x.size(); ++c) {
    const double h = steps(c);
    Eigen::VectorXd xp = x, xm = x;
    xp(c) += h;
    xm(c) -= h;
    j.col(c) = (g(xp) - g(xm)) / (2.0 * h);
  }
  return j;
}

/// Central differences of g: R^N -> R^M at x, column by column, step h_c = step max(1, |x_c|).
template <class Fn>
Eigen::MatrixXd centralDifferences(const Fn& g, const Eigen::VectorXd& x, double step = 1e-6) {
  Eigen::VectorXd steps(x.size());
  for (int c = 0; c < x.size(); ++c) steps(c) = step * std::max(1.0, std::abs(x(c)));
  return centralDifferences(g, x, steps);
}

/// EXPECTs |J_rc - FD_rc| <= tol (1 + |J_rc| + 1e-3 max_c |J_rc|) for every entry.
template <class Fn>
void expectJacobianMatchesDifferences(const Eigen::MatrixXd& jacobian, const Fn& g,
                                      const Eigen::VectorXd& x, const std::string& what,
                                      double tol = 2e-6, double step = 1e-6) {
  const Eigen::MatrixXd fd = centralDifferences(g, x, step);
  ASSERT_EQ(fd.rows(), jacobian.rows()) << what;
  ASSERT_EQ(fd.cols(), jacobian.cols()) << what;
  for (int r = 0; r < fd.rows(); ++r) {
    const double row_scale = jacobian.row(r).cwiseAbs().maxCoeff();
    for (int c = 0; c < fd.cols(); ++c) {
      const double scale = 1.0 + std::abs(jacobian(r, c)) + 1e-3 * row_scale;
      EXPECT_NEAR(jacobian(r, c), fd(r, c), tol * scale)
          << what << " d[" << r << "]/dx[" << c << "]";
    }
  }
}

}  // namespace motomu::test
