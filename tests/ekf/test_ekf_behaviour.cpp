/// @file test_ekf_behaviour.cpp
/// The rules around the EKF core: mu_max bounds and sigma cap, last-good reset on non-finite
/// results, gate re-admission of a lost channel, the paper filter's structure switching with
/// hysteresis and hand-over, holds at coasting / standstill / wheel lock, missing channels.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "default_model.hpp"
#include "motomu/core/config.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/friction_filter.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::ekf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// States [a, mu]; x_k = x_{k-1} (NaN when u.torques.front == 999); y = [a + mu, a].
struct FakeModel {
  static constexpr int kStates = 2;
  static constexpr int kMeasurements = 2;
  static constexpr int kMuIndex = 1;  // the last state
  using Input = ModelInput;
  template <class T>
  Eigen::Matrix<T, 2, 1> transition(const Eigen::Matrix<T, 2, 1>& x, const Input& u) const {
    Eigen::Matrix<T, 2, 1> out = x;
    if (u.torques.front == 999.0) out(0) = T(kNaN);
    return out;
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> measurement(const Eigen::Matrix<T, 2, 1>& x, const Input&) const {
    Eigen::Matrix<T, 2, 1> y;
    y << x(0) + x(1), x(0);
    return y;
  }
};

FrictionFilter<FakeModel> fakeFilter() {
  FrictionFilter<FakeModel> f;
  f.q_density << 1e-3, 1e-2;
  f.r = Eigen::Vector2d(0.01, 0.01).asDiagonal();
  f.mu_lo = 0.05;
  f.mu_hi = 1.6;
  f.mu_var_max = 0.25;
  f.initialise(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.01, 0.04).asDiagonal());
  return f;
}

TEST(FrictionFilter, MuIsClampedToItsBoundsWithTheCovarianceKept) {
  FrictionFilter<FakeModel> f = fakeFilter();
  ModelInput u;
  // y0 = a + mu = 5 with a = 0 pulls mu far above 1.6.
  bool clamped = false;
  for (int k = 0; k < 200; ++k) {
    const auto res = f.step(FakeModel{}, u, Eigen::Vector2d(5.0, 0.0), false);
    clamped |= res.clamped;
    EXPECT_LE(f.mu(), 1.6);
    EXPECT_TRUE(f.healthy());
  }
  EXPECT_TRUE(clamped);
  EXPECT_EQ(f.mu(), 1.6);
  // Data pointing back inside: the filter leaves the bound at once.
  f.step(FakeModel{}, u, Eigen::Vector2d(0.8, 0.0), false);
  EXPECT_LT(f.mu(), 1.6);
  f.initialise(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.01, 0.04).asDiagonal());
  for (int k = 0; k < 200; ++k) f.step(FakeModel{}, u, Eigen::Vector2d(-5.0, 0.0), false);
  EXPECT_EQ(f.mu(), 0.05);
}

TEST(FrictionFilter, SigmaOfMuIsCappedAndPStaysPositiveDefinite) {
  FrictionFilter<FakeModel> f = fakeFilter();
  ModelInput u;
  u.dt = 10.0;  // huge random-walk growth per step, no data
  for (int k = 0; k < 20; ++k) f.step(FakeModel{}, u, Eigen::Vector2d(kNaN, kNaN), false);
  EXPECT_NEAR(f.muSigma(), 0.5, 1e-12);
  EXPECT_TRUE(f.healthy());
}

TEST(FrictionFilter, NonFiniteResultResetsToTheLastGoodState) {
  FrictionFilter<FakeModel> f = fakeFilter();
  ModelInput u;
  f.step(FakeModel{}, u, Eigen::Vector2d(1.2, 0.1), false);
  const Eigen::Vector2d x_good = f.ekf.x;
  const Eigen::Matrix2d p_good = f.ekf.P;
  u.torques.front = 999.0;  // the model returns NaN
  const auto res = f.step(FakeModel{}, u, Eigen::Vector2d(1.2, 0.1), false);
  EXPECT_TRUE(res.reset);
  EXPECT_EQ(f.ekf.x, x_good);
  EXPECT_EQ(f.ekf.P, p_good);
  u.torques.front = 0.0;
  EXPECT_FALSE(f.step(FakeModel{}, u, Eigen::Vector2d(1.2, 0.1), false).reset);
}

TEST(FrictionFilter, HoldKeepsMuAndALostChannelIsReadmitted) {
  FrictionFilter<FakeModel> f = fakeFilter();
  f.gate_chi2 = 9.0;
  f.gate_reset = 5;
  ModelInput u;
  // Hold: mu does not move although y0 says so.
  f.step(FakeModel{}, u, Eigen::Vector2d(1.3, 0.0), true);
  EXPECT_EQ(f.mu(), 1.0);
  // A persistent jump of a (y1 = 3): gated 5 times, then re-admitted.
  int gated = 0;
  for (int k = 0; k < 5; ++k) {
    const auto res = f.step(FakeModel{}, u, Eigen::Vector2d(kNaN, 3.0), false);
    gated += (res.report.gated & 2u) != 0;
  }
  EXPECT_EQ(gated, 5);
  const double a_before = f.ekf.x(0);
  const auto res = f.step(FakeModel{}, u, Eigen::Vector2d(kNaN, 3.0), false);
  EXPECT_EQ(res.report.used & 2u, 2u);
  EXPECT_EQ(f.readmitted, 1);
  EXPECT_GT(f.ekf.x(0), a_before + 0.5);
  // Implausible values are never re-admitted.
  f.plausible << 10.0, 10.0;
  for (int k = 0; k < 20; ++k) {
    const auto r = f.step(FakeModel{}, u, Eigen::Vector2d(kNaN, 1e9), false);
    EXPECT_EQ(r.report.gated & 2u, 2u);
  }
}

// ---------------------------------------------------------------------------------------
// The estimators on hand-made sample streams.

using test_support::defaultModel;

/// A bike at constant speed v with free-rolling wheels (zero slip, a_x from drag).
Sample cruise(double t, double v, double t1 = 0.0, double t2 = 0.0) {
  const BikeParameters& b = defaultModel().bike;
  Sample s;
  s.t = t;
  s.T1 = t1;
  s.T2 = t2;
  s.ax = -resistiveForce(b, v) / b.mass;
  s.omega1 = v / b.radius_front;
  s.omega2 = v / b.radius_rear;
  return s;
}

TEST(PaperEkf, StructureFollowsTheTorquesWithHysteresis) {
  EkfOptions o = EkfOptions::defaults(EkfVariant::kSwitching);
  o.torque_on = 5.0;
  o.torque_off = 2.0;
  PaperEkf ekf(defaultModel(), o);
  double t = 0.0;
  auto feed = [&](double t1, double t2) { return ekf.update(cruise(t += 1e-3, 20.0, t1, t2)); };
  ekf.update(cruise(0.0, 20.0));
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kCoast);
  // The structure follows the torque held over the interval, i.e. one sample later.
  feed(0.0, 10.0);
  Estimate e = feed(0.0, 10.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kDrive);
  EXPECT_EQ(ekf.activeWheel(), Wheel::kRear);
  EXPECT_NE(e.status, EstimateStatus::kHold);
  feed(0.0, 3.0);  // below torque_on, above torque_off: stays
  feed(0.0, 3.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kDrive);
  feed(0.0, 1.0);
  e = feed(0.0, 1.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kCoast);
  EXPECT_EQ(e.status, EstimateStatus::kHold);
  EXPECT_EQ(e.detail, "coast");
  EXPECT_EQ(ekf.activeWheel(), Wheel::kRear);  // coasting keeps the last structure
  feed(-3.0, 0.0);                             // below torque_on: still coasting
  feed(-3.0, 0.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kCoast);
  feed(-50.0, 0.0);
  feed(-50.0, 0.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kBrake);
  EXPECT_EQ(ekf.activeWheel(), Wheel::kFront);
  EXPECT_EQ(ekf.counters().switches, 1);
  // Both torques: the larger magnitude wins when a structure is chosen afresh.
  feed(0.0, 0.0);
  feed(0.0, 0.0);
  feed(-20.0, 60.0);
  feed(-20.0, 60.0);
  EXPECT_EQ(ekf.mode(), PaperEkf::Mode::kDrive);
}

TEST(PaperEkf, HandOverKeepsSpeedAndMuAndStartsOmegaFromItsMeasurement) {
  PaperEkf ekf(defaultModel(), EkfOptions::defaults(EkfVariant::kSwitching));
  double t = 0.0;
  ekf.update(cruise(t, 20.0));
  for (int k = 0; k < 200; ++k) ekf.update(cruise(t += 1e-3, 20.0, 0.0, 10.0));
  ASSERT_EQ(ekf.activeWheel(), Wheel::kRear);
  const double v = ekf.filter().ekf.x(wheel::kVx);
  const double mu = ekf.filter().mu();
  const double p_vmu = ekf.filter().ekf.P(wheel::kVx, wheel::kMu);
  // The front wheel measures a slightly different speed than the rear before the switch.
  Sample s = cruise(t += 1e-3, 20.0, -50.0, 0.0);
  ekf.update(s);
  s = cruise(t += 1e-3, 20.0, -50.0, 0.0);
  s.omega1 += 0.2;
  const Estimate e = ekf.update(s);
  ASSERT_EQ(ekf.activeWheel(), Wheel::kFront);
  // switch_hold: mu_max held right after the hand-over.
  EXPECT_EQ(e.status, EstimateStatus::kHold);
  EXPECT_EQ(e.detail, "switch");
  EXPECT_NEAR(ekf.filter().ekf.x(wheel::kVx), v, 0.02);
  EXPECT_NEAR(ekf.filter().mu(), mu, 1e-3);
  // omega_1 starts from its measurement (the rear wheel's omega differs by ~1.4 rad/s here;
  // within the step the tyre model pulls it towards v_x / r_1).
  EXPECT_NEAR(ekf.filter().ekf.x(wheel::kOmega), s.omega1, 0.4);
  EXPECT_NEAR(ekf.filter().ekf.P(wheel::kVx, wheel::kMu), p_vmu, 0.5 * std::abs(p_vmu) + 1e-6);
  EXPECT_TRUE(ekf.filter().healthy());
  // After switch_hold (0.05 s) the brake structure estimates again.
  Estimate later;
  for (int k = 0; k < 60; ++k) later = ekf.update(cruise(t += 1e-3, 20.0, -50.0, 0.0));
  EXPECT_NE(later.status, EstimateStatus::kHold) << later.detail;
}

TEST(JointEkf, LockedWheelAndStandstillHoldMu) {
  JointEkf ekf(defaultModel(), EkfOptions::defaults(EkfVariant::kJoint));
  double t = 0.0;
  ekf.update(cruise(t, 15.0));
  for (int k = 0; k < 50; ++k) ekf.update(cruise(t += 1e-3, 15.0));
  const double mu = ekf.filter().mu();
  // Front wheel locked at 15 m/s: the sudden jump of omega_1 is first gated (an outlier
  // until it persists for gate_reset samples), mu_max is held throughout.
  Estimate e;
  for (int k = 0; k < 60; ++k) {
    Sample s = cruise(t += 1e-3, 15.0, -300.0, 0.0);
    s.omega1 = 0.0;
    e = ekf.update(s);
    EXPECT_TRUE(e.status == EstimateStatus::kHold || e.status == EstimateStatus::kGated)
        << toString(e.status);
    EXPECT_EQ(e.mu_max, mu);
  }
  EXPECT_EQ(e.status, EstimateStatus::kHold);
  EXPECT_EQ(e.detail, "lock");
  // Standstill.
  JointEkf still(defaultModel(), EkfOptions::defaults(EkfVariant::kJoint));
  still.update(cruise(0.0, 0.0));
  e = still.update(cruise(1e-3, 0.0));
  EXPECT_EQ(e.status, EstimateStatus::kHold);
  EXPECT_EQ(e.detail, "standstill");
}

TEST(JointEkf, MissingChannelsAndBadTorquesAreReported) {
  JointEkf ekf(defaultModel(), EkfOptions::defaults(EkfVariant::kJoint));
  double t = 0.0;
  ekf.update(cruise(t, 20.0));
  Sample s = cruise(t += 1e-3, 20.0);
  s.ax = kNaN;
  EXPECT_EQ(ekf.update(s).status, EstimateStatus::kMissing);
  s = cruise(t += 1e-3, 20.0);
  s.T2 = 1e9;
  EXPECT_EQ(ekf.update(s).status, EstimateStatus::kGated);
  EXPECT_EQ(ekf.counters().bad_torque, 1);
  s = cruise(t += 1e-3, 20.0);
  s.omega2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ekf.update(s).status, EstimateStatus::kGated);
  EXPECT_EQ(ekf.counters().gated_omega2, 1);
  // A repeated time stamp: nothing to predict, the last estimate is repeated.
  const Estimate a = ekf.update(cruise(t, 20.0));
  EXPECT_EQ(a.status, EstimateStatus::kMissing);
  // A gap longer than max_gap re-anchors the wheel states.
  const Estimate b = ekf.update(cruise(t += 0.5, 19.0));
  EXPECT_EQ(ekf.counters().gaps, 1);
  EXPECT_NEAR(b.omega1, 19.0 / defaultModel().bike.radius_front, 0.2);
  EXPECT_TRUE(std::isfinite(b.mu_max));
}

}  // namespace
}  // namespace motomu::ekf
