#pragma once
/// @file joint_model_check.hpp
/// Shared by the joint-EKF model tests: the default estimator model, and F and H of a joint
/// model (AD) checked against finite differences with the shared checker.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <utility>

#include "../common/derivative_check.hpp"
#include "default_model.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/ekf_core.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::ekf::test {

using motomu::test::expectJacobianMatchesDifferences;

using motomu::test_support::defaultModel;

/// F = d transition / dx and H = d measurement / dx of `jm` at (x, u) by AD, each checked
/// against central differences (relative tolerance `tol`); returned for further checks.
template <class Model>
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> checkedJacobians(
    const Model& jm, const typename Model::template StateT<double>& x, const ModelInput& u,
    const std::string& what, double tol = 5e-6) {
  constexpr int N = Model::kStates;
  constexpr int M = Model::kMeasurements;
  using V = Eigen::Matrix<double, N, 1>;
  Eigen::Matrix<double, N, 1> fv;
  Eigen::Matrix<double, N, N> f;
  valueAndJacobian<N, N>([&](const auto& s) { return jm.transition(s, u); }, x, &fv, &f);
  Eigen::Matrix<double, M, 1> hv;
  Eigen::Matrix<double, M, N> h;
  valueAndJacobian<N, M>([&](const auto& s) { return jm.measurement(s, u); }, x, &hv, &h);
  const auto transition = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return jm.template transition<double>(V(z), u);
  };
  const auto measurement = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return jm.template measurement<double>(V(z), u);
  };
  motomu::test::expectJacobianMatchesDifferences(f, transition, Eigen::VectorXd(x), what + " F",
                                                 tol);
  motomu::test::expectJacobianMatchesDifferences(h, measurement, Eigen::VectorXd(x), what + " H",
                                                 tol);
  return {f, h};
}

/// The message of the InputError that reading `yaml` as joint (or switching) EKF options
/// gives, or "" when it reads.
inline std::string optionError(const std::string& yaml, EkfVariant variant = EkfVariant::kJoint) {
  try {
    EkfOptions::fromConfig(ConfigMap(YAML::Load(yaml), "cfg.yaml"), variant);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace motomu::ekf::test
