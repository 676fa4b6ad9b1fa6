/// @file test_mhe_stiffness.cpp
/// The MHE model with slip stiffness scales as window parameters: exact (AD) derivatives of an
/// interval's next state and residuals with respect to [x; mu; k] against the shared FD
/// checker, at a braking/driving point and near the peak, and the parameters' true bounds and
/// random walk.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <vector>

#include "default_model.hpp"
#include "mhe_model_check.hpp"
#include "motomu/core/config.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/mhe/motorcycle_model.hpp"

namespace motomu::mhe {
namespace {

using test_support::perWheelModel;

MotorcycleModelSettings settings() {
  MotorcycleModelSettings s;
  s.shared.slip_stiffness.mode = StiffnessMode::kEstimate;
  s.shared.slip_stiffness.min = 0.6;
  s.shared.slip_stiffness.max = 1.4;
  s.shared.slip_stiffness.q = 2e-5;
  return s;
}

template <int NK>
void checkDerivatives(double slip1, double slip2, double t1, double t2) {
  using Model = MotorcycleMheModel<false, NK>;
  const Model m(perWheelModel(), settings());
  std::vector<MheSample> s(5);
  for (MheSample& x : s) {
    x.h = 1e-3;
    x.t1 = t1;
    x.t2 = t2;
    x.ax = -1.0;
    x.omega1 = 20.0 * (1.0 + slip1) / perWheelModel().bike.radius_front;
    x.omega2 = 20.0 * (1.0 + slip2) / perWheelModel().bike.radius_rear;
  }
  const MheInterval d = m.makeInterval(s, 20.0, 0.0, 1.1, 0.9);
  constexpr int NX = Model::kStates, NP = Model::kParams, NA = NX + NP;
  Eigen::VectorXd z(NA);
  z << 20.0, s[0].omega1, s[0].omega2, 0.9, Eigen::VectorXd::Constant(NK, 1.1);
  if (NK == 2) z(NA - 1) = 0.85;
  const Eigen::MatrixXd jac =
      test::checkedIntervalJacobian(m, d, z, "mhe NK=" + std::to_string(NK));
  // The stiffness columns are not zero where a tyre slips.
  EXPECT_GT(jac.rightCols(NK).cwiseAbs().maxCoeff(), 0.0);
}

TEST(MheStiffness, DerivativesMatchFiniteDifferences) {
  checkDerivatives<1>(-0.02, 0.01, -200.0, 100.0);  // small slip
  checkDerivatives<2>(-0.02, 0.01, -200.0, 100.0);
  checkDerivatives<1>(-0.12, 0.0, -900.0, 0.0);  // front near the peak
  checkDerivatives<2>(0.0, 0.1, 0.0, 700.0);     // rear near the peak
}

TEST(MheStiffness, ParametersHaveTrueBoundsAndARandomWalk) {
  const MotorcycleMheModel<false, 2> m(perWheelModel(), settings());
  EXPECT_DOUBLE_EQ(m.paramLower()(1), 0.6);
  EXPECT_DOUBLE_EQ(m.paramUpper()(2), 1.4);
  EXPECT_DOUBLE_EQ(m.paramLower()(0), settings().shared.mu_lower);
  MheInterval d;
  d.duration = 0.04;
  EXPECT_NEAR(m.parameterSigma(d)(1), std::sqrt(2e-5 * 0.04), 1e-15);
  const MotorcycleMheModel<true, 1> rw(perWheelModel(), settings());
  EXPECT_EQ(rw.kParams, 1);
  EXPECT_DOUBLE_EQ(rw.paramUpper()(0), 1.4);
}

}  // namespace
}  // namespace motomu::mhe
