/// @file test_plant_robustness.cpp
/// "No NaN anywhere in the plant for any input": seeded random and extreme states, torques and
/// friction levels (v = 0, tiny and negative speeds, locked and over-spinning wheels, |T| up to
/// 1e5 N m); the tyre force opposes the slip velocity for either direction of travel; a bike
/// sliding backwards on a locked wheel is brought to rest; non-finite inputs are errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/simulation/simulation.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

bool finite(const PlantState<double>& x) { return x.allFinite(); }

bool finite(const PlantEvaluation& e) {
  for (double q : {e.fz1, e.fz2, e.forces.fx1, e.forces.fx2, e.forces.kappa1, e.forces.kappa2,
                   e.forces.resistance, e.forces.ax, e.kx1, e.kx2, e.ground_force}) {
    if (!std::isfinite(q)) return false;
  }
  return e.dx.allFinite();
}

/// A value from a list of extremes or, half of the time, uniform in [lo, hi].
double pick(std::mt19937_64& rng, std::initializer_list<double> extremes, double lo, double hi) {
  std::uniform_int_distribution<std::size_t> which(0, 2 * extremes.size() - 1);
  const std::size_t i = which(rng);
  if (i < extremes.size()) return *(extremes.begin() + i);
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TEST(PlantFuzz, RandomAndExtremeInputsStayFinite) {
  const Scenario s = Scenario::defaults();
  std::mt19937_64 rng(20240611);
  int advanced = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double lambda = pick(rng, {0.05, 1.0, 3.0}, 0.05, 3.0);
    Plant plant(s.bike, s.front_tyre, s.rear_tyre, PlantOptions{}, FrictionSchedule({{0, lambda}}));
    PlantState<double> x;
    x(kVx) = pick(rng, {0.0, 1e-12, -1e-12, 0.3, -0.3, -30.0, 80.0}, -30.0, 80.0);
    x(kOmega1) = pick(rng, {0.0, 1e-9, 3000.0}, 0.0, 300.0);
    x(kOmega2) = pick(rng, {0.0, 1e-9, 3000.0}, 0.0, 300.0);
    plant.setState(x);
    const double t1 = pick(rng, {0.0, -1e5, 1e5, -1e-9}, -3000.0, 0.0);
    const double t2 = pick(rng, {0.0, 1e5, -1e5, 1e-9}, 0.0, 3000.0);
    const PlantEvaluation e = plant.evaluate(t1, t2);
    ASSERT_TRUE(finite(e)) << "trial " << trial << " x " << x.transpose() << " T " << t1 << " "
                           << t2 << " lambda " << lambda;
    EXPECT_NEAR(e.fz1 + e.fz2, s.bike.mass * s.bike.gravity, 1e-6 * s.bike.mass * s.bike.gravity);
    for (int k = 0; k < 5; ++k) {
      plant.advance(t1, t2);
      ++advanced;
      ASSERT_TRUE(finite(plant.state()))
          << "trial " << trial << " step " << k << " from x " << x.transpose() << " T " << t1 << " "
          << t2 << " lambda " << lambda;
      // A friction brake never spins a wheel backwards.
      if (t1 < 0) {
        ASSERT_GE(plant.state()(kOmega1), 0.0);
      }
      if (t2 < 0) {
        ASSERT_GE(plant.state()(kOmega2), 0.0);
      }
    }
  }
  EXPECT_EQ(advanced, 3000);
}

TEST(PlantFuzz, TyreForceOpposesTheSlipVelocityInBothDirections) {
  // Sliding friction does negative work: F_xi (v_x - omega_i r_i) <= 0 whatever the sign of
  // v_x. (Slip kappa = -(v_x - omega r)/max(|v_x|, v_min) already carries the direction, so
  // the plant evaluates the MF at V_x = |v_x|: the MF's own sign flip for V_x < 0 belongs to a
  // slip defined with the signed speed.)
  const Scenario s = Scenario::defaults();
  const Plant plant(s.bike, s.front_tyre, s.rear_tyre);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-25.0, 25.0), omega(0.0, 100.0);
  for (int i = 0; i < 2000; ++i) {
    PlantState<double> x;
    x << speed(rng), omega(rng), omega(rng);
    const PlantEvaluation e = plant.evaluate(x, 0.0, 0.0);
    const double slip1 = x(kVx) - x(kOmega1) * s.bike.radius_front;
    const double slip2 = x(kVx) - x(kOmega2) * s.bike.radius_rear;
    ASSERT_LE(e.forces.fx1 * slip1, 0.0) << x.transpose();
    ASSERT_LE(e.forces.fx2 * slip2, 0.0) << x.transpose();
  }
}

TEST(PlantFuzz, SlidingBackwardsOnLockedWheelsComesToRest) {
  // Rolled backwards onto a slope's foot, say: v_x = -3 m/s, both wheels locked by the brakes.
  const Scenario s = Scenario::defaults();
  Plant plant(s.bike, s.front_tyre, s.rear_tyre);
  PlantState<double> x;
  x << -3.0, 0.0, 0.0;
  plant.setState(x);
  double speed = 3.0;
  for (int k = 0; k < 2000; ++k) {
    plant.advance(-400.0, -400.0);
    const double v = plant.state()(kVx);
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_LE(std::abs(v), speed + 1e-12) << "the friction must slow the slide, step " << k;
    speed = std::abs(v);
  }
  EXPECT_LT(speed, 0.01);
}

TEST(PlantFuzz, SawtoothFromStandstillStaysFinite) {
  Scenario s = Scenario::defaults();
  s.initial_speed = 0.0;
  s.duration = 4.0;
  const SimulationResult r = simulate(s);
  // The whole run is logged (one row per sensor sample, t = 0 .. duration) ...
  const std::size_t rows = static_cast<std::size_t>(std::lround(s.duration * s.sensors.rate)) + 1;
  ASSERT_EQ(r.log.samples.size(), rows);
  ASSERT_EQ(r.log.truth.size(), rows);
  EXPECT_DOUBLE_EQ(r.log.samples.front().t, 0.0);
  EXPECT_NEAR(r.log.samples.back().t, s.duration, 1e-9);
  // ... from rest, and the manoeuvre's drive torque gets the bike moving.
  EXPECT_EQ(r.log.truth.front().vx, 0.0);
  double v_max = 0.0;
  for (const TruthSample& t : r.log.truth) v_max = std::max(v_max, t.vx);
  EXPECT_GT(v_max, 1.0);
  for (std::size_t i = 0; i < r.log.samples.size(); ++i) {
    const Sample& m = r.log.samples[i];
    const TruthSample& t = r.log.truth[i];
    for (double v : {m.T1, m.T2, m.ax, m.omega1, m.omega2, t.vx, t.kappa1, t.kappa2, t.fx1, t.fx2,
                     t.fz1, t.fz2, t.mu1, t.mu2}) {
      ASSERT_TRUE(std::isfinite(v)) << "sample " << i;
    }
  }
}

TEST(PlantFuzz, NonFiniteInputsAreErrorsNotNaN) {
  const Scenario s = Scenario::defaults();
  Plant plant(s.bike, s.front_tyre, s.rear_tyre);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(plant.reset(nan), std::invalid_argument);
  EXPECT_THROW(plant.reset(-1.0), std::invalid_argument);
  PlantState<double> x;
  for (int i = 0; i < kPlantStates; ++i) {
    for (double bad : {nan, inf, -inf}) {
      x << 10.0, 30.0, 30.0;
      x(i) = bad;
      EXPECT_THROW(plant.setState(x), std::invalid_argument) << i << " " << bad;
    }
  }
  plant.reset(10.0);
  for (double bad : {nan, inf, -inf}) {
    EXPECT_THROW(plant.advance(bad, 0.0), std::invalid_argument);
    EXPECT_THROW(plant.advance(0.0, bad), std::invalid_argument);
  }
  EXPECT_TRUE(finite(plant.state()));
  EXPECT_EQ(plant.stepIndex(), 0);  // a rejected step does not advance
}

TEST(PlantFuzz, NonFiniteTorquesInATorqueFileAreInputErrors) {
  const std::string path = test_support::tempPath("torque.csv").string();
  struct Case {
    const char* row;
    const char* column;
  };
  for (const Case& c : {Case{"1,nan,0", "T1"}, Case{"1,0,NaN", "T2"}, Case{"1,,0", "T1"},
                        Case{"1,0,inf", "T2"}, Case{"1,-inf,0", "T1"}, Case{"1,0,1e999", "T2"},
                        Case{"nan,0,0", "t"}, Case{"1,0,-Infinity", "T2"}}) {
    std::ofstream(path) << "t,T1,T2\n0,0,0\n" << c.row << "\n2,0,0\n";
    try {
      TorqueTable::fromCsvFile(path);
      ADD_FAILURE() << "no error for " << c.row;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), 3) << msg;
      EXPECT_EQ(e.key(), c.column) << msg;
      EXPECT_NE(msg.find(path + ":3: key '" + std::string(c.column) + "'"), std::string::npos)
          << msg;
    }
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace motomu
