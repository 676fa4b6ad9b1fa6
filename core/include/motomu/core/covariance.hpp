#pragma once
/// @file covariance.hpp
/// The covariance steps every Kalman-type recursion shares (the EKF cores, the information
/// bound's recursion): the symmetrisation and the Joseph-form measurement update.

namespace motomu {

/// P <- (P + P^T) / 2, through a temporary: evaluated in place, P + P^T would read entries
/// already overwritten and leave P unsymmetric.
template <class Matrix>
void symmetrize(Matrix& p) {
  p = 0.5 * (p + p.transpose()).eval();
}

/// The measurement update of a covariance in Joseph form (Simon 2006, eq. 5.19), exact for
/// any gain K, optimal or not (a gain with rows set to 0 for "consider" states included):
///
///   P <- (I - K H) P (I - K H)^T + K R K^T,   then symmetrised
///
/// with H the measurement Jacobian (m x n), R the measurement noise covariance (m x m) and K
/// the gain (n x m), e.g. K = P H^T (H P H^T + R)^-1. Cov is a square fixed- or dynamic-size
/// Eigen matrix; no heap allocation for fixed sizes.
template <class Cov, class Gain, class Jacobian, class Noise>
void josephUpdate(Cov& p, const Gain& k, const Jacobian& h, const Noise& r) {
  const Cov a = Cov::Identity(p.rows(), p.cols()) - k * h;
  p = a * p * a.transpose() + k * r * k.transpose();
  symmetrize(p);
}

}  // namespace motomu
