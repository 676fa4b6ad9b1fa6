/// @file test_plant.cpp
/// Plant checks: coast-down loses speed by drag only, free rolling has ~zero slip, the loads
/// satisfy the pitch balance and sum to m g, the algebraic loop is solved to its tolerance,
/// mu_max follows its definition, wheel lock / standstill / huge torques give no NaN, wheelie
/// and stoppie stop the run, RK4 step-size agreement and order.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "motomu/simulation/simulation.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

/// Default bike and tyres, no noise, `duration` seconds of `type`.
Scenario quiet(ManoeuvreType type, double duration, double speed) {
  Scenario s = Scenario::defaults();
  s.manoeuvre.type = type;
  s.duration = duration;
  s.initial_speed = speed;
  s.sensors.noise = {0.0, 0.0, 0.0};
  return s;
}

bool allFinite(const SimulationResult& r) {
  for (const Sample& s : r.log.samples) {
    for (double v : {s.t, s.T1, s.T2, s.ax, s.omega1, s.omega2}) {
      if (!std::isfinite(v)) return false;
    }
  }
  for (const TruthSample& t : r.log.truth) {
    for (double v : {t.vx, t.omega1, t.omega2, t.mu_max, t.lambda_mux, t.kappa1, t.kappa2, t.fx1,
                     t.fx2, t.fz1, t.fz2, t.mu1, t.mu2}) {
      if (!std::isfinite(v)) return false;
    }
  }
  return true;
}

bool hasEvent(const SimulationResult& r, SimulationEventType type, int wheel) {
  for (const auto& e : r.events) {
    if (e.type == type && e.wheel == wheel) return true;
  }
  return false;
}

TEST(Plant, CoastDownLosesSpeedByDragOnly) {
  // Free-rolling wheels: I_i domega_i/dt = -r_i F_xi and omega_i r_i ~ v_x, so the bike obeys
  //   (m + I_1/r_1^2 + I_2/r_2^2) dv/dt = -F_res(v).
  // Integrate that scalar ODE independently (RK4, 0.1 ms) and compare.
  const Scenario s = quiet(ManoeuvreType::kCoastDown, 20.0, 30.0);
  const SimulationResult r = simulate(s);
  ASSERT_EQ(r.log.truth.size(), 20001u);
  const BikeParameters& b = s.bike;
  const double m_eff = b.mass + b.inertia_front / (b.radius_front * b.radius_front) +
                       b.inertia_rear / (b.radius_rear * b.radius_rear);
  auto dv = [&](double v) { return -resistiveForce(b, v) / m_eff; };
  double v = 30.0, max_err = 0.0;
  const double h = 1e-4;
  for (int k = 0; k <= 200000; ++k) {
    if (k % 10 == 0) max_err = std::max(max_err, std::abs(v - r.log.truth[k / 10].vx));
    const double k1 = dv(v), k2 = dv(v + 0.5 * h * k1), k3 = dv(v + 0.5 * h * k2),
                 k4 = dv(v + h * k3);
    v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double lost = 30.0 - r.log.truth.back().vx;
  EXPECT_GT(lost, 5.0);  // drag does slow the bike
  // The difference is the tiny rolling slip needed to decelerate the wheels (|kappa| ~ 1e-4).
  EXPECT_LT(max_err, 2e-3) << "speed lost " << lost;
  for (const TruthSample& t : r.log.truth) {
    ASSERT_LT(std::abs(t.kappa1), 1e-3);
    ASSERT_LT(std::abs(t.kappa2), 1e-3);
  }
}

TEST(Plant, FreeRollingFrontWheelHasZeroSlipAtConstantSpeed) {
  Scenario s = quiet(ManoeuvreType::kConstantSpeed, 10.0, 20.0);
  const SimulationResult r = simulate(s);
  const TruthSample& end = r.log.truth.back();
  EXPECT_NEAR(end.vx, 20.0, 1e-3);
  EXPECT_LT(std::abs(end.kappa1), 1e-6);  // no torque, no acceleration: no force, no slip
  EXPECT_LT(std::abs(end.fx1), 0.05);
  // The driven rear wheel carries F_res with a small positive slip ~ F_res / K_x.
  EXPECT_GT(end.kappa2, 0.0);
  EXPECT_LT(end.kappa2, 0.01);
  EXPECT_NEAR(end.fx2, resistiveForce(s.bike, end.vx), 1.0);
}

TEST(Plant, LoadsSatisfyPitchBalanceAndSumToWeight) {
  Scenario s = quiet(ManoeuvreType::kSawtooth, 8.0, 20.0);
  const SimulationResult r = simulate(s);
  const BikeParameters& b = s.bike;
  const double mg = b.mass * b.gravity;
  ASSERT_FALSE(r.log.truth.empty());
  double max_sum_err = 0.0, max_loop_err = 0.0, max_transfer = 0.0;
  for (const TruthSample& t : r.log.truth) {
    max_sum_err = std::max(max_sum_err, std::abs(t.fz1 + t.fz2 - mg));
    // The algebraic loop: the loads belong to S = F_x1 + F_x2 - F_roll(v) of the same forces.
    const double s_ground = t.fx1 + t.fx2 - b.rolling_resistance * mg * smoothSign(t.vx, 0.1);
    const WheelLoads<double> w = loadsFromGroundForce(b, s_ground);
    max_loop_err = std::max(max_loop_err, std::abs(w.front - t.fz1));
    max_transfer = std::max(max_transfer, std::abs(t.fz1 - mg * b.cg_to_rear / b.wheelbase));
  }
  EXPECT_LT(max_sum_err, 1e-9 * mg);
  // Fixed-point tolerance 1e-9 (m g + |S|), S < m g here; times h/p < 1 for the load.
  EXPECT_LT(max_loop_err, 2e-9 * mg);
  EXPECT_GT(max_transfer, 500.0);  // the sawtooth does transfer load
}

TEST(Plant, MuMaxIsLambdaTimesMeanStaticPeakFriction) {
  Scenario s = quiet(ManoeuvreType::kCoastDown, 3.0, 20.0);
  s.friction = {{0.0, 1.0}, {1.0, 0.5}, {2.0005, 0.8}};
  const SimulationResult r = simulate(s);
  const double mg = s.bike.mass * s.bike.gravity;
  const double fz1 = mg * s.bike.cg_to_rear / s.bike.wheelbase, fz2 = mg - fz1;
  const double ref = 0.5 * (peakFriction(s.front_tyre, fz1) + peakFriction(s.rear_tyre, fz2));
  EXPECT_NEAR(r.mu_reference, ref, 1e-12);
  ASSERT_EQ(r.friction_steps.size(), 2u);
  EXPECT_DOUBLE_EQ(r.friction_steps[0].t, 1.0);
  EXPECT_DOUBLE_EQ(r.friction_steps[1].t, 2.001);  // first plant step at or after 2.0005 s
  EXPECT_DOUBLE_EQ(r.friction_steps[1].lambda_before, 0.5);
  EXPECT_DOUBLE_EQ(r.log.truth[999].lambda_mux, 1.0);
  EXPECT_DOUBLE_EQ(r.log.truth[1000].lambda_mux, 0.5);
  EXPECT_DOUBLE_EQ(r.log.truth[2001].lambda_mux, 0.8);
  EXPECT_NEAR(r.log.truth[1500].mu_max, 0.5 * ref, 1e-12);
}

TEST(Plant, RollingResistanceAndDragAtTheGroundUnloadTheRearAtStart) {
  // Free rolling at t = 0: S = -F_roll, so F_z1 = (m g b + F_roll h)/p.
  const Scenario s = quiet(ManoeuvreType::kCoastDown, 0.01, 20.0);
  const SimulationResult r = simulate(s);
  const BikeParameters& b = s.bike;
  const double mg = b.mass * b.gravity;
  const double roll = b.rolling_resistance * mg * smoothSign(20.0, 0.1);
  EXPECT_NEAR(r.log.truth[0].fz1, (mg * b.cg_to_rear + roll * b.cg_height) / b.wheelbase, 1e-6);
  EXPECT_NEAR(r.log.samples[0].ax, -resistiveForce(b, 20.0) / b.mass, 1e-12);
}

TEST(Plant, StandstillHasNoNaN) {
  for (ManoeuvreType type : {ManoeuvreType::kCoastDown, ManoeuvreType::kConstantSpeed}) {
    const SimulationResult r = simulate(quiet(type, 2.0, 0.0));
    ASSERT_TRUE(allFinite(r));
    EXPECT_EQ(r.log.truth.back().vx, 0.0);
    EXPECT_EQ(r.log.truth.back().omega1, 0.0);
  }
  // Braking at standstill: the brake cannot spin the wheel backwards.
  Scenario s = quiet(ManoeuvreType::kBraking, 2.0, 0.0);
  s.manoeuvre.braking = {0.0, 0.0, 800.0};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(allFinite(r));
  for (const TruthSample& t : r.log.truth) {
    ASSERT_EQ(t.omega1, 0.0);
    ASSERT_EQ(t.vx, 0.0);
  }
  EXPECT_TRUE(r.events.empty());  // no lock event below lock_speed
}

TEST(Plant, PullAwayFromStandstillSubStepsAndStaysFinite) {
  // Drive torque from rest: the slip denominator is v_min, the slip mode is fastest here and
  // the plant sub-steps RK4 (tau = I v_min / (r^2 K_x) < h).
  Scenario s = quiet(ManoeuvreType::kConstantSpeed, 5.0, 0.0);
  s.manoeuvre.constant_speed = {10.0, 0.3};  // ~3 m/s^2: well below the wheelie limit
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(allFinite(r));
  EXPECT_GT(r.substeps, r.plant_steps);
  // The speed loop (F_res compensated, effective mass) is first order: v = 10 (1 - e^{-0.3 t}).
  EXPECT_NEAR(r.log.truth.back().vx, 10.0 * (1.0 - std::exp(-1.5)), 0.05);
}

TEST(Plant, HardBrakingLocksTheFrontWheelWithoutNaN) {
  // Wet road (lambda 0.6: peak mu ~ 0.82 < a/h = 1.19, no stoppie on the way through the
  // peak) and a brake torque far beyond what the tyre transmits: the wheel locks.
  Scenario s = quiet(ManoeuvreType::kBraking, 8.0, 20.0);
  s.manoeuvre.braking = {0.5, 0.0, 3000.0};
  s.friction = {{0.0, 0.6}};
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(allFinite(r));
  EXPECT_TRUE(hasEvent(r, SimulationEventType::kWheelLock, 1));
  EXPECT_FALSE(r.stopped_early);
  bool locked_seen = false;
  for (std::size_t i = 0; i < r.log.truth.size(); ++i) {
    const TruthSample& t = r.log.truth[i];
    ASSERT_GE(t.omega1, 0.0);
    if (t.omega1 == 0.0 && t.vx > 1.0) {
      locked_seen = true;
      EXPECT_DOUBLE_EQ(t.kappa1, -1.0);  // kappa = -v/|v| when locked above v_min
    }
  }
  EXPECT_TRUE(locked_seen);
  EXPECT_LT(r.log.truth.back().vx, 0.05);  // the sliding tyre stops the bike
}

/// Writes a torque file and returns a torque_csv scenario using it.
Scenario torqueScenario(const std::string& name, const std::string& csv, double duration,
                        double speed) {
  const std::string path = test_support::writeTempFile(name + ".csv", csv).string();
  Scenario s = quiet(ManoeuvreType::kTorqueCsv, duration, speed);
  s.manoeuvre.torque_file = path;
  s.manoeuvre.torque_table = TorqueTable::fromCsvFile(path);
  return s;
}

TEST(Plant, DriveTorqueBeyondTheWheelieLimitIsAReportedWheelie) {
  // 1500 N m at the rear exceeds what the tyre transmits; on its way through the peak
  // (mu_x ~ 1.36 > b/h = 1.075) the front wheel lifts, then the spinning tyre's force drops
  // (mu ~ 0.8 at large slip) and it lands again.
  Scenario s = torqueScenario("wheelie", "t,T1,T2\n0,0,1500\n3,0,1500\n", 3.0, 20.0);
  const SimulationResult clamp = simulate(s);
  ASSERT_TRUE(allFinite(clamp));
  EXPECT_FALSE(clamp.stopped_early);
  ASSERT_TRUE(hasEvent(clamp, SimulationEventType::kWheelie, 1));
  const SimulationEvent& ev = clamp.events.front();
  EXPECT_GT(ev.t_end, ev.t);
  EXPECT_LT(ev.t, 0.5);
  int lifted = 0;
  for (const TruthSample& t : clamp.log.truth) {
    ASSERT_GE(t.fz1, 0.0);  // a lifted wheel is clamped, never a negative load
    if (t.fz1 == 0.0) {
      ++lifted;
      EXPECT_EQ(t.fx1, 0.0);
      EXPECT_EQ(t.mu1, 0.0);
      EXPECT_DOUBLE_EQ(t.fz2, s.bike.mass * s.bike.gravity);
    }
  }
  EXPECT_EQ(lifted, static_cast<int>(std::llround((ev.t_end - ev.t) / s.plant.step)));

  s.plant.stop_on_lift_off = true;
  const SimulationResult stop = simulate(s);
  ASSERT_TRUE(stop.stopped_early);
  ASSERT_EQ(stop.events.size(), 1u);
  EXPECT_EQ(stop.events[0].type, SimulationEventType::kWheelie);
  EXPECT_DOUBLE_EQ(stop.events[0].t, ev.t);
  for (const TruthSample& t : stop.log.truth) ASSERT_GT(t.fz1, 0.0);  // never integrated through
}

TEST(Plant, HugeTorquesStayFinite) {
  for (const char* csv :
       {"t,T1,T2\n0,0,100000\n2,0,100000\n", "t,T1,T2\n0,-100000,0\n2,-100000,0\n",
        "t,T1,T2\n0,-100000,100000\n2,-100000,100000\n"}) {
    const SimulationResult r = simulate(torqueScenario("huge", csv, 2.0, 20.0));
    ASSERT_TRUE(allFinite(r)) << csv;
    ASSERT_FALSE(r.log.truth.empty());
  }
}

TEST(Plant, HighFrictionHardBrakingIsAReportedStoppie) {
  Scenario s = quiet(ManoeuvreType::kBraking, 3.0, 20.0);
  s.manoeuvre.braking = {0.2, 0.5, 5000.0};
  s.friction = {{0.0, 2.0}};  // mu ~ 2.7: the front tyre can lift the rear wheel
  const SimulationResult clamp = simulate(s);
  ASSERT_TRUE(allFinite(clamp));
  EXPECT_TRUE(hasEvent(clamp, SimulationEventType::kStoppie, 2));
  for (const TruthSample& t : clamp.log.truth) ASSERT_GE(t.fz2, 0.0);
  s.plant.stop_on_lift_off = true;
  const SimulationResult stop = simulate(s);
  ASSERT_TRUE(stop.stopped_early);
  EXPECT_TRUE(hasEvent(stop, SimulationEventType::kStoppie, 2));
  for (const TruthSample& t : stop.log.truth) ASSERT_GT(t.fz2, 0.0);
}

TEST(Plant, NonFiniteTorqueIsRejected) {
  const Scenario s = Scenario::defaults();
  Plant plant(s.bike, s.front_tyre, s.rear_tyre);
  plant.reset(20.0);
  EXPECT_THROW(plant.advance(std::numeric_limits<double>::quiet_NaN(), 0.0), std::invalid_argument);
  EXPECT_THROW(plant.advance(0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Plant, ExtremeStatesGiveFiniteForces) {
  const Scenario s = Scenario::defaults();
  Plant plant(s.bike, s.front_tyre, s.rear_tyre);
  PlantState<double> x;
  for (double v : {0.0, 1e-9, 0.5, 20.0, 80.0}) {
    for (double w : {0.0, 1e-6, 50.0, 5000.0}) {
      x << v, w, w;
      for (double torque : {-1e5, 0.0, 1e5}) {
        const PlantEvaluation e = plant.evaluate(x, torque, -torque);
        for (double q : {e.fz1, e.fz2, e.forces.fx1, e.forces.fx2, e.forces.kappa1, e.forces.kappa2,
                         e.dx(0), e.dx(1), e.dx(2)}) {
          ASSERT_TRUE(std::isfinite(q)) << "v " << v << " omega " << w << " T " << torque;
        }
      }
    }
  }
}

TEST(Plant, StepSizesOneAndQuarterMillisecondAgreeOnTheSawtooth) {
  // Same 8 s sawtooth (e = 0.8, lambda 1 -> 0.6 at 4 s) with h = 1 ms and h = 0.25 ms, both
  // logged at 1 kHz. The differences are first order in h: the torques are held per step and
  // the ramp is sampled on each grid (RK4's own error is far smaller, see the next test).
  Scenario s = quiet(ManoeuvreType::kSawtooth, 8.0, 20.0);
  s.friction = {{4.0, 0.6}};
  const SimulationResult coarse = simulate(s);
  s.plant.step = 0.25e-3;
  const SimulationResult fine = simulate(s);
  ASSERT_EQ(coarse.log.truth.size(), fine.log.truth.size());
  double dv = 0, dw = 0, dk = 0, dmu = 0;
  for (std::size_t i = 0; i < coarse.log.truth.size(); ++i) {
    const TruthSample &a = coarse.log.truth[i], &b = fine.log.truth[i];
    ASSERT_DOUBLE_EQ(coarse.log.samples[i].t, fine.log.samples[i].t);
    dv = std::max(dv, std::abs(a.vx - b.vx));
    dw = std::max({dw, std::abs(a.omega1 - b.omega1), std::abs(a.omega2 - b.omega2)});
    dk = std::max({dk, std::abs(a.kappa1 - b.kappa1), std::abs(a.kappa2 - b.kappa2)});
    dmu = std::max({dmu, std::abs(a.mu1 - b.mu1), std::abs(a.mu2 - b.mu2)});
  }
  EXPECT_LT(dv, 5e-3);  // m/s
  EXPECT_LT(dw, 2e-2);  // rad/s
  EXPECT_LT(dk, 1e-4);  // slip
  EXPECT_LT(dmu, 1.5e-3);
  ASSERT_EQ(coarse.segments.size(), fine.segments.size());
  for (std::size_t g = 0; g < coarse.segments.size(); ++g) {
    EXPECT_NEAR(coarse.segments[g].excitation, fine.segments[g].excitation, 1e-4);
  }
}

TEST(Plant, Rk4IsFourthOrderForAHeldTorque) {
  // Constant brake torque from t = 0 (identical input on every grid): the error against
  // h = 0.125 ms falls by ~2^4 per halving of h.
  Scenario s = quiet(ManoeuvreType::kBraking, 2.0, 25.0);
  s.manoeuvre.braking = {0.0, 0.0, 600.0};
  s.sensors.rate = 250;
  double err[3];
  s.plant.step = 0.125e-3;
  const SimulationResult ref = simulate(s);
  const double hs[3] = {1e-3, 0.5e-3, 0.25e-3};
  for (int i = 0; i < 3; ++i) {
    s.plant.step = hs[i];
    const SimulationResult r = simulate(s);
    ASSERT_EQ(r.log.truth.size(), ref.log.truth.size());
    err[i] = 0;
    for (std::size_t j = 0; j < r.log.truth.size(); ++j) {
      err[i] = std::max(err[i], std::abs(r.log.truth[j].mu1 - ref.log.truth[j].mu1));
    }
  }
  EXPECT_LT(err[0], 1e-4);
  EXPECT_GT(err[0] / err[1], 10.0);
  EXPECT_GT(err[1] / err[2], 10.0);
}

}  // namespace
}  // namespace motomu
