/// @file test_ekf_stiffness.cpp
/// The slip stiffness scale k of the shared friction model and the joint EKF that estimates
/// it: exact (AD) Jacobians against finite differences at the awkward points (zero slip, near
/// the peak, wheel lock, close to a bound of k), the bounded coordinate, the options and the
/// filter learning k on a simulated log with softer tyres.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "../common/derivative_check.hpp"
#include "joint_model_check.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/ekf_core.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/models.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::ekf {
namespace {

const EstimatorModel& model() { return test::defaultModel(); }

struct Point {
  std::string name;
  double vx, kappa1, kappa2, mu, k1, k2, t1, t2, ax_prev;
};

// Zero slip, small slip, near the peak (driving and braking), beyond it, a locked front
// wheel, a spinning rear, k close to its bounds (the bounded coordinate's flat ends).
const Point kPoints[] = {
    {"zero_slip", 15.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0},
    {"small_slip", 20.0, -0.005, 0.01, 1.1, 0.85, 1.15, -50.0, 80.0, 0.2},
    {"near_peak_drive", 20.0, 0.0, 0.09, 0.9, 1.0, 1.3, 0.0, 600.0, 3.0},
    {"near_peak_brake", 18.0, -0.1, 0.0, 0.8, 0.7, 1.0, -700.0, 0.0, -5.0},
    {"beyond_peak", 20.0, -0.3, 0.25, 0.5, 1.2, 0.9, -300.0, 300.0, 0.0},
    {"front_locked", 12.0, -1.0, 0.0, 0.7, 1.0, 1.0, -900.0, 0.0, -6.0},
    {"rear_spinning", 10.0, 0.0, 0.6, 0.5, 1.0, 1.0, 0.0, 600.0, 2.0},
    {"near_bounds", 20.0, -0.02, 0.03, 1.0, 0.52, 1.58, -100.0, 100.0, 0.0},
};

double omegaFor(double vx, double kappa, double r, double v_min) {
  return (vx + kappa * std::max(std::abs(vx), v_min)) / r;
}

template <int NK>
void checkJointModel(const Point& p) {
  const BoundedScale kb{0.5, 1.6};
  const JointModelT<NK> jm(FrictionModel(model(), FrictionModelSettings{}), kb);
  typename JointModelT<NK>::template StateT<double> x;
  x.template head<4>() << p.vx, omegaFor(p.vx, p.kappa1, model().bike.radius_front, model().v_min),
      omegaFor(p.vx, p.kappa2, model().bike.radius_rear, model().v_min), p.mu;
  if constexpr (NK == 1) x(joint::kStiffness) = kb.coordinate(p.k1);
  if constexpr (NK == 2) {
    x(joint::kStiffness) = kb.coordinate(p.k1);
    x(joint::kStiffness + 1) = kb.coordinate(p.k2);
  }
  ModelInput u;
  u.dt = 1e-3;
  u.torques = {p.t1, p.t2};
  u.op = jm.model().operatingPoint(loadsFromAcceleration(model().bike, p.ax_prev));
  u.substeps = jm.model().substeps(u.dt, jm.slipRate(u, x, p.vx));
  const std::string what = p.name + " NK=" + std::to_string(NK);
  const auto [f, h] = test::checkedJacobians(jm, x, u, what);
  if constexpr (NK > 0) {
    // The stiffness column is not structurally zero where the slip is not (it is at zero
    // slip: the force there is 0 whatever k).
    if (p.kappa1 != 0.0 || p.kappa2 != 0.0) {
      EXPECT_GT(h.rightCols(NK).cwiseAbs().maxCoeff(), 0.0) << what;
    }
  }
}

TEST(SlipStiffness, JointJacobiansMatchFiniteDifferences) {
  for (const Point& p : kPoints) {
    checkJointModel<0>(p);
    checkJointModel<1>(p);
    checkJointModel<2>(p);
  }
}

TEST(SlipStiffness, ForceDerivativeInTheScaleMatchesFiniteDifferences) {
  const SimplifiedMf& tyre = model().rear;
  using Ad = AdScalar<2>;
  for (double kappa : {0.0, 1e-4, -0.01, 0.05, 0.1, -0.12, 0.3, -1.0}) {
    for (double k : {0.5, 0.85, 1.0, 1.3}) {
      const double fz = 1500.0, mu = 0.9;
      const Ad f = tyre.fx(Ad(fz), Ad(kappa), Ad(mu, 2, 0), Ad(k, 2, 1));
      Eigen::MatrixXd jac(1, 2);
      jac.row(0) = f.derivatives().transpose();
      const auto g = [&](const Eigen::VectorXd& z) {
        Eigen::VectorXd out(1);
        out(0) = tyre.fx(fz, kappa, z(0), z(1));
        return out;
      };
      Eigen::VectorXd z(2);
      z << mu, k;
      test::expectJacobianMatchesDifferences(jac, g, z, "fx at kappa " + std::to_string(kappa),
                                             1e-6);
      // k = 1 is the presumed tyre; the slope at small slip is k K_x.
      EXPECT_NEAR(tyre.fx(fz, kappa, mu, 1.0), tyre.fx(fz, kappa, mu), 1e-12);
    }
  }
  const double fz = 1500.0, h = 1e-7;
  EXPECT_NEAR(tyre.fx(fz, h, 0.9, 0.8) / h, 0.8 * tyre.slipStiffness(fz),
              1e-3 * tyre.slipStiffness(fz));
}

TEST(SlipStiffness, BoundedScaleStaysInsideItsBounds) {
  const BoundedScale kb{0.5, 1.6};
  EXPECT_NEAR(kb.scale(kb.coordinate(1.0)), 1.0, 1e-14);
  EXPECT_NEAR(kb.scale(kb.coordinate(0.7)), 0.7, 1e-14);
  for (double s : {-1e3, -50.0, 0.0, 50.0, 1e3}) {
    EXPECT_GE(kb.scale(s), 0.5);
    EXPECT_LE(kb.scale(s), 1.6);
  }
  const double s = 0.3, d = 1e-6;
  EXPECT_NEAR(kb.slope(s), (kb.scale(s + d) - kb.scale(s - d)) / (2 * d), 1e-8);
}

EkfOptions estimateOptions(bool per_tyre) {
  EkfOptions o = EkfOptions::defaults(EkfVariant::kJoint);
  o.slip_stiffness.mode = StiffnessMode::kEstimate;
  o.slip_stiffness.per_tyre = per_tyre;
  return o;
}

TEST(SlipStiffness, OptionsAreCheckedAndTheFactoryPicksTheLayout) {
  EXPECT_EQ(
      makeJointEkf(model(), EkfOptions::defaults(EkfVariant::kJoint))->update({}).stiffness_count,
      0);
  EXPECT_EQ(makeJointEkf(model(), estimateOptions(false))->update({}).stiffness_count, 1);
  EXPECT_EQ(makeJointEkf(model(), estimateOptions(true))->update({}).stiffness_count, 2);
  EXPECT_THROW(JointEkf(model(), estimateOptions(false)), std::invalid_argument);
  EkfOptions bad = estimateOptions(false);
  bad.slip_stiffness.min = 1.2;  // the prior k = 1 must lie inside the bounds
  EXPECT_THROW(makeJointEkf(model(), bad), InputError);
  EkfOptions paper = EkfOptions::defaults(EkfVariant::kSwitching);
  paper.slip_stiffness.mode = StiffnessMode::kEstimate;  // the paper's filter stays the paper's
  EXPECT_THROW(paper.validate(EkfVariant::kSwitching), InputError);
  const ConfigMap cfg(YAML::Load("slip_stiffness: {mode: estimate, per_tyre: true, q: 2.0e-5}"),
                      "<test>");
  const EkfOptions read = EkfOptions::fromConfig(cfg, EkfVariant::kJoint);
  EXPECT_EQ(read.slip_stiffness.count(), 2);
  EXPECT_DOUBLE_EQ(read.slip_stiffness.q, 2e-5);
  const ConfigMap wrong(YAML::Load("slip_stiffness: {mode: learn}"), "<test>");
  EXPECT_THROW(EkfOptions::fromConfig(wrong, EkfVariant::kJoint), InputError);
  const ConfigMap unknown(YAML::Load("slip_stiffness: {sigma: 0.1}"), "<test>");
  EXPECT_THROW(EkfOptions::fromConfig(unknown, EkfVariant::kJoint), InputError);
}

/// The last estimate of a 40 s run of paper_sawtooth with LKX = lkx on both plant tyres.
Estimate runSoft(double lkx, double excitation, Estimator* est) {
  Scenario sc = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                       "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.duration = 40.0;
  sc.setTyreScaling("both", "LKX", lkx);
  sc.setExcitation(excitation);
  const MeasurementLog log = simulate(sc).log;
  Estimate e;
  for (const Sample& s : log.samples) {
    e = est->update(s);
    EXPECT_TRUE(std::isfinite(e.mu_max) && std::isfinite(e.stiffness[0]));
  }
  return e;
}

TEST(SlipStiffness, SofterTyresAreLearned) {
  // Matched and 20 % softer plant tyres: the learned k follows the plant's LKX (the ratio
  // of the two runs; the simplified MF's own stiffness is not the full MF's, docs/ekf.md).
  auto matched = makeJointEkf(model(), estimateOptions(false));
  auto soft = makeJointEkf(model(), estimateOptions(false));
  const Estimate em = runSoft(1.0, 0.8, matched.get());
  const Estimate es = runSoft(0.8, 0.8, soft.get());
  EXPECT_NEAR(es.stiffness[0] / em.stiffness[0], 0.8, 0.04);
  EXPECT_TRUE(es.stiffness_learned);
  EXPECT_LT(es.stiffness_sigma[0], 0.03);
  EXPECT_NEAR(es.mu_max, em.mu_max, 0.05 * em.mu_max);
}

}  // namespace
}  // namespace motomu::ekf
