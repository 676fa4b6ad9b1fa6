#pragma once
/// @file mhe_model_check.hpp
/// Shared by the MHE model tests: the Jacobian of one interval's [next state; whitened
/// residuals] with respect to [x; p] by AD, checked against central differences with the
/// shared checker.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "../common/derivative_check.hpp"
#include "motomu/mhe/autodiff.hpp"
#include "motomu/mhe/motorcycle_model.hpp"

namespace motomu::mhe::test {

/// d [x_next; residuals] / d [x; p] of `m` over interval `d` at z = [x; p] (AD), checked
/// against finite differences (relative tolerance `tol`); returned for further checks.
template <class Model>
Eigen::MatrixXd checkedIntervalJacobian(const Model& m, const MheInterval& d,
                                        const Eigen::VectorXd& z, const std::string& what,
                                        double tol = 5e-6) {
  constexpr int NX = Model::kStates, NP = Model::kParams, NA = NX + NP;
  const auto g = [&](const Eigen::VectorXd& v) {
    Eigen::Matrix<double, NX, 1> x = v.template head<NX>(), next;
    Eigen::Matrix<double, NP, 1> p = v.template tail<NP>();
    std::vector<double> res(m.residualCount(d));
    m.evaluate(x, p, d, &next, res.data());
    Eigen::VectorXd out(NX + res.size());
    out << next, Eigen::Map<Eigen::VectorXd>(res.data(), static_cast<Eigen::Index>(res.size()));
    return out;
  };
  using T = AdScalar<NA>;
  Eigen::Matrix<T, NX, 1> xa, na;
  Eigen::Matrix<T, NP, 1> pa;
  for (int i = 0; i < NX; ++i) xa(i) = T(z(i), NA, i);
  for (int i = 0; i < NP; ++i) pa(i) = T(z(NX + i), NA, NX + i);
  std::vector<T> ra(m.residualCount(d), T(0.0));
  m.evaluate(xa, pa, d, &na, ra.data());
  Eigen::MatrixXd jac(NX + static_cast<Eigen::Index>(ra.size()), NA);
  for (int i = 0; i < NX; ++i) jac.row(i) = na(i).derivatives().transpose();
  for (std::size_t i = 0; i < ra.size(); ++i) {
    jac.row(NX + static_cast<Eigen::Index>(i)) = ra[i].derivatives().transpose();
  }
  motomu::test::expectJacobianMatchesDifferences(jac, g, z, what, tol);
  return jac;
}

}  // namespace motomu::mhe::test
