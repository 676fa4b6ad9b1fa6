#pragma once
/// @file synthetic.hpp
/// Synthetic mu-kappa points from a known tyre plus seeded Gaussian noise, and a central
/// finite-difference Jacobian for checking the exact (AD) ones.
#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "derivative_check.hpp"
#include "motomu/identification/fit_data.hpp"
#include "motomu/identification/least_squares.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu::test_support {

inline std::string rearTyrePath() {
  return std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir";
}

/// mu = F_x0 / F_z (+ N(0, sigma)) at every load and slip of the grids.
inline identification::FitData syntheticFrictionData(const MfTyre& truth,
                                                     const std::vector<double>& loads,
                                                     const std::vector<double>& slips, double sigma,
                                                     unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  identification::FitData d;
  d.source = "synthetic";
  d.target = identification::FitTarget::kFriction;
  for (double fz : loads) {
    for (double k : slips) {
      identification::FitPoint p;
      p.fz = fz;
      p.kappa = k;
      p.value = pureLongitudinalForce<double>(truth, fz, k, 0.0, 10.0).fx / fz + noise(rng);
      d.points.push_back(p);
    }
  }
  return d;
}

/// n slips evenly in [lo, hi].
inline std::vector<double> slipGrid(double lo, double hi, int n) {
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(lo + (hi - lo) * i / (n - 1));
  return s;
}

/// Central differences of the residuals, step h_j = rel * max(|x_j|, 1).
inline Eigen::MatrixXd finiteDifferenceJacobian(const identification::LeastSquaresProblem& p,
                                                const Eigen::VectorXd& x, double rel = 1e-6) {
  const auto residuals = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd r;
    p.evaluate(v, r, nullptr);
    return r;
  };
  return test::centralDifferences(residuals, x, rel);
}

}  // namespace motomu::test_support
