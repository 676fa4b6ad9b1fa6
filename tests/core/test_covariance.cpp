/// The shared covariance steps (core/covariance.hpp): the Joseph-form update against the
/// Kalman update's other forms, and the symmetrisation.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "motomu/core/covariance.hpp"

namespace motomu {
namespace {

using Mat4 = Eigen::Matrix<double, 4, 4>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Jac = Eigen::Matrix<double, 2, 4>;
using Gain = Eigen::Matrix<double, 4, 2>;

/// A symmetric positive definite prior, a Jacobian and a noise covariance.
struct Problem {
  Mat4 p;
  Jac h;
  Mat2 r;
  Problem() {
    Mat4 l;
    l << 1.0, 0, 0, 0, 0.3, 0.8, 0, 0, -0.2, 0.1, 0.5, 0, 0.4, -0.3, 0.2, 0.9;
    p = l * l.transpose();
    h << 1.0, 0.5, 0.0, -0.3, 0.0, 0.2, 1.5, 0.7;
    r << 0.04, 0.01, 0.01, 0.09;
  }
  /// K = P H^T (H P H^T + R)^-1 by an LLT solve.
  Gain optimalGain() const {
    const Mat2 s = h * p * h.transpose() + r;
    return s.llt().solve(h * p).transpose();
  }
};

TEST(Covariance, JosephUpdateWithTheOptimalGainIsTheKalmanUpdate) {
  const Problem pr;
  const Gain k = pr.optimalGain();
  Mat4 joseph = pr.p;
  josephUpdate(joseph, k, pr.h, pr.r);
  // The short form (I - K H) P and the information form (P^-1 + H^T R^-1 H)^-1.
  const Mat4 plain = (Mat4::Identity() - k * pr.h) * pr.p;
  const Mat4 info_form =
      (pr.p.llt().solve(Mat4::Identity()) + pr.h.transpose() * pr.r.llt().solve(pr.h))
          .llt()
          .solve(Mat4::Identity());
  EXPECT_LT((joseph - plain).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((joseph - info_form).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(joseph, joseph.transpose());
}

TEST(Covariance, JosephUpdateIsTheErrorCovarianceForAnyGain) {
  // With a gain that is not optimal (a "consider" state: row 2 of K zeroed) the error
  // e+ = (I - K H) e - K v has covariance (I - K H) P (I - K H)^T + K R K^T exactly; the short
  // form (I - K H) P is then wrong.
  const Problem pr;
  Gain k = pr.optimalGain();
  k.row(2).setZero();
  Mat4 joseph = pr.p;
  josephUpdate(joseph, k, pr.h, pr.r);
  const Mat4 a = Mat4::Identity() - k * pr.h;
  const Mat4 exact = a * pr.p * a.transpose() + k * pr.r * k.transpose();
  EXPECT_LT((joseph - exact).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT((joseph - a * pr.p).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(Eigen::LLT<Mat4>(joseph).info(), Eigen::Success);
  // Zero gain: nothing learnt.
  Mat4 none = pr.p;
  josephUpdate(none, Gain::Zero().eval(), pr.h, pr.r);
  EXPECT_EQ(none, pr.p);
}

TEST(Covariance, JosephUpdateTakesDynamicSizes) {
  const Problem pr;
  Eigen::MatrixXd p = pr.p;
  josephUpdate(p, Eigen::MatrixXd(pr.optimalGain()), Eigen::MatrixXd(pr.h), Eigen::MatrixXd(pr.r));
  Mat4 fixed = pr.p;
  josephUpdate(fixed, pr.optimalGain(), pr.h, pr.r);
  EXPECT_LT((p - fixed).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Covariance, SymmetrizeAveragesBothTriangles) {
  // An unsymmetric matrix: the mean of both triangles exactly, upper and lower alike (an
  // in-place P = (P + P^T) / 2 would read entries it has already overwritten).
  Mat4 m;
  m << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16;
  const Mat4 expected = 0.5 * (m + m.transpose()).eval();
  symmetrize(m);
  EXPECT_EQ(m, expected);
  EXPECT_EQ(m, m.transpose());
  EXPECT_EQ(m(0, 3), 8.5);
}

}  // namespace
}  // namespace motomu
