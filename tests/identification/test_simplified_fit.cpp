/// @file test_simplified_fit.cpp
/// The simplified MF fitted to the full MF: AD Jacobian against finite differences, exact
/// recovery where the simplified MF can equal the full MF, error reduction on a manoeuvre.
#include <gtest/gtest.h>

#include <cmath>

#include "motomu/core/error.hpp"
#include "motomu/identification/simplified_fit.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "synthetic.hpp"

namespace motomu::identification {
namespace {

const std::vector<SimplifiedParameter> kAll = {
    SimplifiedParameter::kC,   SimplifiedParameter::kEDrive, SimplifiedParameter::kEBrake,
    SimplifiedParameter::kKx1, SimplifiedParameter::kKx2,    SimplifiedParameter::kKx3};

SimplifiedFitSet gridSet(const MfTyre& tyre, double mu_ref, std::vector<double> loads) {
  SimplifiedFitSet s{"grid", tyre, mu_ref, {}};
  for (double fz : loads) {
    for (double k : test_support::slipGrid(-0.3, 0.3, 61)) s.points.push_back({fz, k, 1.0});
    for (double k : test_support::slipGrid(-0.2, 0.2, 21)) s.points.push_back({fz, k, 0.5});
  }
  return s;
}

TEST(SimplifiedResiduals, JacobianMatchesFiniteDifferences) {
  const MfTyre t = MfTyre::fromFile(test_support::rearTyrePath());
  for (SlipStiffnessLaw law :
       {SlipStiffnessLaw::kFull, SlipStiffnessLaw::kLinear, SlipStiffnessLaw::kProportional}) {
    SimplifiedMfOptions o;
    o.stiffness_law = law;
    const SimplifiedMf s = SimplifiedMf::fromTyre(t, o);
    std::vector<SimplifiedTarget> targets;
    for (double fz : {300.0, 1500.0, 3000.0}) {
      for (double k : {-1.0, -0.2, -0.01, 0.0, 1e-4, 0.05, 0.3, 2.0})
        targets.push_back({fz, k, 1.2, 500.0});
    }
    const SimplifiedResiduals p(s, targets, kAll);
    Eigen::VectorXd x(6);
    x << 1.5, 0.2, 0.7, 24.0, -3.0, 0.3;
    Eigen::VectorXd r;
    Eigen::MatrixXd j;
    p.evaluate(x, r, &j);
    const Eigen::MatrixXd fd = test_support::finiteDifferenceJacobian(p, x);
    for (int c = 0; c < 6; ++c) {
      for (int i = 0; i < j.rows(); ++i) {
        EXPECT_NEAR(j(i, c), fd(i, c), 1e-6 * std::max(1.0, fd.col(c).cwiseAbs().maxCoeff()))
            << toString(law) << " " << toString(kAll[c]) << " point " << i;
      }
    }
  }
}

/// With no load dependence of mu and E and no shifts, SimplifiedMf::fromTyre equals the full
/// MF everywhere: the fit must return to it from a perturbed start.
TEST(SimplifiedFit, RecoversTheExactSimplifiedMf) {
  MfTyre t = MfTyre::fromFile(test_support::rearTyrePath());
  t.pdx2 = 0.0;
  t.pex2 = 0.0;
  t.pex3 = 0.0;
  const SimplifiedMf exact = SimplifiedMf::fromTyre(t);
  // Start: the rule applied to the original file at another reference load, stiffness off.
  SimplifiedMfOptions other;
  other.reference_load = 2400.0;
  SimplifiedMf start =
      SimplifiedMf::fromTyre(MfTyre::fromFile(test_support::rearTyrePath()), other);
  start.kx1 *= 0.9;
  start.kx2 = 0.0;
  SimplifiedFitOptions all;
  all.parameters = kAll;
  const SimplifiedFitResult r =
      fitSimplifiedMf(start, {gridSet(t, t.pdx1, {800.0, 1600.0, 2400.0})}, all);
  EXPECT_GT(r.rms_before, 0.01);
  EXPECT_LT(r.rms_after, 1e-10);
  EXPECT_NEAR(r.fitted.c, exact.c, 1e-8);
  EXPECT_NEAR(r.fitted.e_drive, exact.e_drive, 1e-7);
  EXPECT_NEAR(r.fitted.e_brake, exact.e_brake, 1e-7);
  EXPECT_NEAR(r.fitted.kx1, exact.kx1, 1e-6);
  EXPECT_NEAR(r.fitted.kx2, exact.kx2, 1e-6);
  EXPECT_NEAR(r.fitted.kx3, exact.kx3, 1e-6);
}

TEST(SimplifiedFit, ReducesTheMismatchOverAManoeuvre) {
  Scenario sc = Scenario::defaults();
  sc.duration = 24.0;
  const SimulationResult sim = simulateTruth(sc);
  const std::vector<VisitedPoint> front = visitedPoints(sim.log.truth, 1, 20);
  const std::vector<VisitedPoint> rear = visitedPoints(sim.log.truth, 2, 20);
  ASSERT_GT(front.size(), 500u);
  const SimplifiedFitSet fs{"front", sc.front_tyre, sim.mu_reference, front};
  const SimplifiedFitSet rs{"rear", sc.rear_tyre, sim.mu_reference, rear};
  const SimplifiedMf start = SimplifiedMf::fromTyre(sc.rear_tyre);
  const SimplifiedFitResult r = fitSimplifiedMf(start, {fs, rs});
  EXPECT_LT(r.rms_after, 0.7 * r.rms_before) << r.rms_before << " -> " << r.rms_after;
  EXPECT_LE(r.max_after, r.max_before);
  EXPECT_GT(r.fitted.c, 1.0);
  EXPECT_LT(r.fitted.c, 2.0);
  EXPECT_LE(r.fitted.e_brake, 1.0);
  EXPECT_THROW(visitedPoints(sim.log.truth, 3), std::invalid_argument);
  SimplifiedFitSet bad = fs;
  bad.points = {{-1.0, 0.1, 1.0}};
  EXPECT_THROW(fitSimplifiedMf(start, {bad}), InputError);
  EXPECT_THROW(fitSimplifiedMf(start, {}), InputError);
}

}  // namespace
}  // namespace motomu::identification
