#pragma once
/// @file autodiff.hpp
/// The forward-mode AD scalar of every estimator (EKF Jacobians, MHE gradients and
/// Gauss-Newton Hessians). atan for it, missing in Eigen 3.4, comes with the tyre models
/// (tyre_impl.hpp, detail::mfAtan).

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace motomu {

/// Forward-mode AD scalar with a fixed-size gradient of length N.
template <int N>
using AdScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

}  // namespace motomu
