/// @file test_log_import_drivetrain.cpp
/// Importing what loggers record (docs/log_import.md): drive torque from engine torque and the
/// engaged gear (a gear channel or inferred from engine speed / rear wheel speed, clutch-open
/// and neutral samples flagged), brake torque from line pressures and the bike file's calipers,
/// wheel speeds from ABS pulse frequencies; the bike file's drivetrain and calipers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "motomu/core/error.hpp"
#include "motomu/log/log_format.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/vehicle/bike_hardware.hpp"
#include "motomu/vehicle/motorcycle.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using motomu::test_support::readTextFile;
using motomu::test_support::writeTempFile;

constexpr double kPi = 3.14159265358979323846;
const std::string kShippedBike = std::string(MOTOMU_DATA_DIR) + "/data/bikes/sport_tourer.yaml";

/// The shipped sport tourer (with its drivetrain) and a front caliper; the rear caliper is
/// left to the documented assumption.
fs::path bikeWithFrontCaliper(const std::string& name = "bike.yaml") {
  return writeTempFile(name, readTextFile(kShippedBike) +
                                 "brakes:\n  front: {piston_area: 1.6e-3, pad_friction: 0.42, "
                                 "effective_radius: 0.135, discs: 2}\n");
}

/// A simulated ride's measurements written as a logger would record them: ms time, km/h
/// front wheel speed, ABS pulse frequency at the rear (48 teeth), a_x in g, front and rear
/// brake-line pressures in bar, engine torque and speed at 200 Hz, gear and clutch at 50 Hz.
/// A shift schedule (up above 6500 rpm, down below 4000) picks the gear; `neutral` and
/// `clutch_open` windows (s) are written as neutral (gear 0) and clutch lever pulled.
struct LoggerRide {
  std::vector<motomu::Sample> truth;  ///< the canonical samples converted
  std::vector<int> gear;              ///< engaged gear per sample (0: neutral)
  std::vector<bool> clutch_open;      ///< clutch channel says open
  std::string csv;
};

LoggerRide convertToLogger(const motomu::MeasurementLog& log, const motomu::BikeParameters& bike,
                           const motomu::Drivetrain& d, double front_gain, double rear_gain,
                           double neutral_from, double neutral_to, double clutch_from,
                           double clutch_to) {
  LoggerRide r;
  const int n_gears = static_cast<int>(d.gear_ratios.size());
  std::ostringstream out;
  out << "# logger export\n\"Time [ms]\",\"WheelSpdF [km/h]\",\"WheelPulseR [Hz]\",\"AccX [g]\","
         "\"BrkPressF [bar]\",\"BrkPressR [bar]\",\"EngTorque [Nm]\",\"EngSpd [rpm]\",\"Gear\","
         "\"ClutchSw\",\"GPS\"\n";
  int gear = 3;
  char buf[512];
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const motomu::Sample& s = log.samples[k];
    const double rpm = [&](int g) { return s.omega2 * d.overallRatio(g) * 60.0 / (2 * kPi); }(gear);
    if (rpm > 6500 && gear < n_gears) ++gear;
    if (rpm < 4000 && gear > 1) --gear;
    const bool neutral = s.t >= neutral_from && s.t < neutral_to;
    const bool open = s.t >= clutch_from && s.t < clutch_to;
    const double ratio = d.overallRatio(gear);
    const double engine_torque = s.T2 > 0 ? s.T2 / (d.efficiency * ratio) : 0.0;
    const double p_rear = s.T2 < 0 ? -s.T2 / rear_gain : 0.0;
    const double p_front = -s.T1 / front_gain;
    // Engine speed: the wheel's times the ratio, except while the clutch slips (+20 %).
    const double engine_speed = s.omega2 * ratio * (open ? 1.2 : 1.0) * 60.0 / (2 * kPi);
    r.truth.push_back(s);
    r.gear.push_back(neutral ? 0 : gear);
    r.clutch_open.push_back(open);
    const bool slow = k % 5 == 0, slowest = k % 20 == 0;  // 200 Hz and 50 Hz channels
    std::string e_t, e_n, g, c;
    if (slow) {
      std::snprintf(buf, sizeof buf, "%.9g", engine_torque);
      e_t = buf;
      std::snprintf(buf, sizeof buf, "%.9g", engine_speed);
      e_n = buf;
    }
    if (slowest) {
      g = std::to_string(neutral ? 0 : gear);
      c = open ? "1" : "0";
    }
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,%s,%s,%s,x\n", s.t * 1e3,
                  s.omega1 * bike.radius_front * 3.6, s.omega2 * 48 / (2 * kPi), s.ax / 9.80665,
                  p_front, p_rear, e_t.c_str(), e_n.c_str(), g.c_str(), c.c_str());
    out << buf;
  }
  r.csv = out.str();
  return r;
}

/// The description of that logger file; `gear` is the T2 gear entry.
std::string loggerDescription(const std::string& bike, const std::string& gear) {
  return "rate: 1000\nmax_hold: 0.05\nbike: " + bike +
         "\n"
         "time: {column: \"Time [ms]\", unit: ms}\n"
         "signals:\n"
         "  ax: {column: \"AccX [g]\", unit: g}\n"
         "  omega1: {column: \"WheelSpdF [km/h]\", unit: km/h}\n"
         "  omega2: {column: \"WheelPulseR [Hz]\", unit: Hz, teeth: 48}\n"
         "  T1: {brake_pressure: \"BrkPressF [bar]\", unit: bar}\n"
         "  T2:\n"
         "    engine_torque: \"EngTorque [Nm]\"\n"
         "    unit: N m\n"
         "    gear: " +
         gear +
         "\n"
         "    clutch: {column: \"ClutchSw\", open_above: 0.5}\n"
         "    rear_brake: {brake_pressure: \"BrkPressR [bar]\", unit: bar}\n";
}

class LoggerRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    motomu::Scenario sc = motomu::Scenario::defaults();
    sc.duration = 6.0;
    sim_ = new motomu::SimulationResult(motomu::simulate(sc));
  }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static motomu::SimulationResult* sim_;
};
motomu::SimulationResult* LoggerRoundTrip::sim_ = nullptr;

/// Imports the ride with `gear_entry` and checks T1, T2, omega against the simulated log;
/// returns the report.
/// `neutral`: write a neutral window 1.0 .. 1.2 s into the gear channel.
motomu::ImportReport importAndCompare(const motomu::MeasurementLog& log,
                                      const std::string& gear_entry, bool neutral,
                                      LoggerRide* ride_out) {
  const fs::path bike_path = bikeWithFrontCaliper();
  const motomu::BikeParameters bike = motomu::BikeParameters::fromYamlFile(bike_path.string());
  const motomu::BikeHardware hw = motomu::BikeHardware::fromYamlFile(bike_path.string());
  const double front_gain = hw.brake_front.torquePerPascal() * 1e5;
  const double rear_gain = motomu::BrakeCaliper::assumedRear().torquePerPascal() * 1e5;
  // Neutral 1.0 .. 1.2 s, clutch pulled 4.0 .. 4.3 s (engine speed 20 % off meanwhile).
  LoggerRide ride = convertToLogger(log, bike, hw.drivetrain, front_gain, rear_gain, 1.0,
                                    neutral ? 1.2 : 1.0, 4.0, 4.3);
  const auto fmt = motomu::LogFormat::fromYamlFile(
      writeTempFile("ride.yaml", loggerDescription(bike_path.filename().string(), gear_entry))
          .string());
  motomu::ImportReport rep;
  const auto imported = motomu::importLog(writeTempFile("ride.csv", ride.csv).string(), fmt, &rep);
  EXPECT_EQ(imported.samples.size(), log.samples.size());
  int compared = 0;
  for (std::size_t k = 0; k < imported.samples.size() && k < log.samples.size(); ++k) {
    const motomu::Sample& a = imported.samples[k];
    const motomu::Sample& b = log.samples[k];
    EXPECT_NEAR(a.omega1, b.omega1, 1e-6 * (1 + std::abs(b.omega1))) << k;
    EXPECT_NEAR(a.omega2, b.omega2, 1e-6 * (1 + std::abs(b.omega2))) << k;
    EXPECT_NEAR(a.ax, b.ax, 1e-6) << k;
    EXPECT_NEAR(a.T1, b.T1, 1e-5 * (1 + std::abs(b.T1))) << k;
    // Engine torque and gear come at 200 Hz and 50 Hz: compare on their rows (k % 20 == 0),
    // where no held value is older than the sample.
    if (k % 20 != 0) continue;
    if (ride.clutch_open[k] || ride.gear[k] == 0) {
      EXPECT_TRUE(std::isnan(a.T2)) << "flagged sample " << k << " t = " << b.t;
      continue;
    }
    if (std::isnan(a.T2)) continue;  // gear inference off near a shift: counted in the report
    EXPECT_NEAR(a.T2, b.T2, 1e-5 * (1 + std::abs(b.T2))) << k << " t = " << b.t;
    ++compared;
  }
  EXPECT_GT(compared, static_cast<int>(log.samples.size() / 20) * 8 / 10);
  if (ride_out) *ride_out = ride;
  return rep;
}

TEST_F(LoggerRoundTrip, GearChannelReproducesTorquesAndWheelSpeeds) {
  LoggerRide ride;
  const auto rep = importAndCompare(sim_->log, "{column: \"Gear\"}", true, &ride);
  // 1.0 .. 1.2 s neutral (gear 0 on the 50 Hz rows from 1.000 to 1.180 s, held to 1.199 s):
  // 200 samples; clutch 4.0 .. 4.3 s: 300 samples; nothing else flagged.
  EXPECT_EQ(rep.neutral, 200);
  EXPECT_EQ(rep.clutch_open, 300);
  EXPECT_EQ(rep.slow + rep.no_gear_fits, 0);
  EXPECT_EQ(rep.missing[1], 500);  // T2: the flagged samples only
  EXPECT_EQ(rep.missing[0], 0);
  long sum = 0;
  for (long n : rep.gear_samples) sum += n;
  EXPECT_EQ(sum, static_cast<long>(sim_->log.samples.size()) - 500);
  // The ride shifts: more than one gear is used.
  int used = 0;
  for (long n : rep.gear_samples) used += n > 0;
  EXPECT_GE(used, 2);
}

TEST_F(LoggerRoundTrip, InferredGearReproducesTorquesAndFlagsWhatFitsNoRatio) {
  const auto rep =
      importAndCompare(sim_->log, "{engine_speed: \"EngSpd [rpm]\", unit: rpm}", false, nullptr);
  // The clutch channel says open 4.0 .. 4.3 s: flagged as such (before any ratio is tried).
  EXPECT_EQ(rep.clutch_open, 300);
  EXPECT_EQ(rep.neutral, 0);  // only a gear channel says neutral
  EXPECT_EQ(rep.slow, 0);
  // Engine speed (200 Hz, held) over the 1 kHz wheel speed stays within 4 % of the ratio,
  // also at the shifts: nothing else flagged.
  EXPECT_EQ(rep.no_gear_fits, 0);
}

TEST(LoggerImport, InferenceFlagsSlipNeutralAndStandstill) {
  // Hand-made rows, 1 kHz: engine speed / rear wheel speed on the 4th gear ratio (6.048),
  // 30 % off it (clutch slip or neutral), and the wheel below min_wheel_speed.
  const double i4 = 1.6 * 1.35 * 2.8;
  std::string csv = "t,w1,w2,a,p,te,rpm\n";
  char buf[256];
  for (int k = 0; k < 30; ++k) {
    const double w2 = k < 20 ? 50.0 : 1.0;
    const double we = w2 * i4 * (k >= 10 && k < 20 ? 1.3 : 1.0);
    std::snprintf(buf, sizeof buf, "%d,50,%.17g,0,0,100,%.17g\n", k, w2, we * 60 / (2 * kPi));
    csv += buf;
  }
  const std::string desc = "rate: 1000\nbike: " + kShippedBike +
                           "\ntime: {column: t, unit: ms}\nsignals:\n"
                           "  ax: {column: a, unit: m/s^2}\n  omega1: {column: w1, unit: rad/s}\n"
                           "  omega2: {column: w2, unit: rad/s}\n"
                           "  T1: {brake_pressure: p, unit: bar, gain: 30}\n"
                           "  T2: {engine_torque: te, unit: N m, gear: {engine_speed: rpm, unit: "
                           "rpm, min_wheel_speed: 2}}\n";
  const auto fmt = motomu::LogFormat::fromYamlFile(writeTempFile("inf.yaml", desc).string());
  motomu::ImportReport rep;
  const auto log = motomu::importLog(writeTempFile("inf.csv", csv).string(), fmt, &rep);
  ASSERT_EQ(log.samples.size(), 30u);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(log.samples[k].T2, 100 * i4, 1e-9) << k;
  for (int k = 10; k < 30; ++k) EXPECT_TRUE(std::isnan(log.samples[k].T2)) << k;
  EXPECT_EQ(rep.no_gear_fits, 10);
  EXPECT_EQ(rep.slow, 10);
  EXPECT_EQ(rep.gear_samples[3], 10);
  EXPECT_EQ(rep.missing[1], 20);
  // The legacy form: T1 = -gain * p, gain as given (no assumption noted for T1).
  EXPECT_EQ(fmt.signals[0].gain_origin, "gain");
  // Lossless drivetrain (the shipped bike gives no efficiency): noted as an assumption.
  ASSERT_EQ(fmt.assumptions.size(), 1u);
  EXPECT_NE(fmt.assumptions[0].find("efficiency 1"), std::string::npos);
}

TEST(LoggerImport, BrakePressureWithoutGainUsesTheCaliperOrTheNotedAssumption) {
  const std::string csv = "t,w1,w2,a,pf,tq\n0,50,50,0,10,0\n1,50,50,0,20,0\n";
  auto desc = [](const std::string& bike_line) {
    return "rate: 1000\n" + bike_line +
           "time: {column: t, unit: ms}\nsignals:\n"
           "  ax: {column: a, unit: m/s^2}\n  omega1: {column: w1, unit: rad/s}\n"
           "  omega2: {column: w2, unit: rad/s}\n"
           "  T1: {brake_pressure: pf, unit: bar}\n"
           "  T2: {column: tq, unit: N m}\n";
  };
  // No bike file: the assumed front caliper, named in the assumptions.
  auto fmt = motomu::LogFormat::fromYamlFile(writeTempFile("pa.yaml", desc("")).string());
  const double assumed = motomu::BrakeCaliper::assumedFront().torquePerPascal() * 1e5;
  EXPECT_NEAR(assumed, 1e5 * 2 * kPi * 0.016 * 0.016 * 0.45 * 0.140 * 2 * 2, 1e-9);
  EXPECT_EQ(fmt.signals[0].gain_origin, "assumed");
  ASSERT_EQ(fmt.assumptions.size(), 1u);
  EXPECT_NE(fmt.assumptions[0].find("ASSUMED"), std::string::npos);
  auto log = motomu::importLog(writeTempFile("pa.csv", csv).string(), fmt);
  EXPECT_NEAR(log.samples[1].T1, -20 * assumed, 1e-9);
  // The bike file's caliper: T = p A mu r 2 discs.
  const fs::path bike = bikeWithFrontCaliper("caliper_bike.yaml");
  fmt = motomu::LogFormat::fromYamlFile(
      writeTempFile("pb.yaml", desc("bike: " + bike.string() + "\n")).string());
  EXPECT_EQ(fmt.signals[0].gain_origin, "bike");
  EXPECT_TRUE(fmt.assumptions.empty());
  log = motomu::importLog(writeTempFile("pb.csv", csv).string(), fmt);
  EXPECT_NEAR(log.samples[1].T1, -20e5 * 1.6e-3 * 0.42 * 0.135 * 2 * 2, 1e-9);
}

TEST(LoggerImport, GearChannelOutsideTheBikesGearsNamesLineAndColumn) {
  const std::string desc = "rate: 1000\nbike: " + kShippedBike +
                           "\ntime: {column: t, unit: ms}\nsignals:\n"
                           "  ax: {column: a, unit: m/s^2}\n  omega1: {column: w1, unit: rad/s}\n"
                           "  omega2: {column: w2, unit: rad/s}\n"
                           "  T1: {column: t1, unit: N m}\n"
                           "  T2: {engine_torque: te, unit: N m, gear: {column: g}}\n";
  const auto fmt = motomu::LogFormat::fromYamlFile(writeTempFile("g.yaml", desc).string());
  for (const char* bad : {"7", "2.5", "-1"}) {
    const std::string csv =
        std::string("t,w1,w2,a,t1,te,g\n0,1,1,0,0,10,2\n1,1,1,0,0,10,") + bad + "\n";
    try {
      motomu::importLog(writeTempFile("g.csv", csv).string(), fmt);
      ADD_FAILURE() << "gear " << bad << " accepted";
    } catch (const motomu::InputError& e) {
      EXPECT_EQ(fs::path(e.file()).filename(), "g.csv");
      EXPECT_EQ(e.line(), 3) << e.what();
      EXPECT_EQ(e.key(), "g") << e.what();
    }
  }
}

/// The error of reading description `desc` (and `bike`, written as bad_bike.yaml).
void expectDescriptionError(const std::string& desc, const std::string& file, int line,
                            const std::string& key) {
  try {
    motomu::LogFormat::fromYamlFile(writeTempFile("bad_desc.yaml", desc).string());
    ADD_FAILURE() << "accepted: " << desc;
  } catch (const motomu::InputError& e) {
    EXPECT_EQ(fs::path(e.file()).filename().string(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(LoggerImport, BadKeysAndRangesNameFileLineAndKey) {
  const std::string head = "rate: 1000\nbike: " + kShippedBike +
                           "\ntime: {column: t, unit: ms}\nsignals:\n"
                           "  ax: {column: a, unit: m/s^2}\n  omega1: {column: w1, unit: rad/s}\n"
                           "  omega2: {column: w2, unit: rad/s}\n"
                           "  T1: {brake_pressure: p, unit: bar}\n";  // T2 on line 9
  expectDescriptionError(head + "  T2: {engine_torque: te, unit: N m, gear: {colum: g}}\n",
                         "bad_desc.yaml", 9, "signals.T2.gear.colum");
  expectDescriptionError(head + "  T2: {engine_torque: te, unit: N m}\n", "bad_desc.yaml", 9,
                         "signals.T2.gear");
  expectDescriptionError(head +
                             "  T2: {engine_torque: te, unit: N m, gear: {engine_speed: n, "
                             "unit: rpm, tolerance: 0.07}}\n",
                         "bad_desc.yaml", 9, "signals.T2.gear.tolerance");
  expectDescriptionError(head +
                             "  T2: {engine_torque: te, unit: N m, gear: {engine_speed: n, "
                             "unit: rpm, tolerance: 0}}\n",
                         "bad_desc.yaml", 9, "signals.T2.gear.tolerance");
  expectDescriptionError(head +
                             "  T2: {engine_torque: te, unit: N m, gear: {column: g},\n"
                             "       clutch: {column: c}}\n",
                         "bad_desc.yaml", 10, "signals.T2.clutch");
  expectDescriptionError(head + "  T2: {column: tq, unit: N m, gear: {column: g}}\n",
                         "bad_desc.yaml", 9, "signals.T2.gear");
  expectDescriptionError(head +
                             "  T2: {column: tq, unit: N m,\n"
                             "       rear_brake: {brake_pressure: pr, unit: bar, Gain: 3}}\n",
                         "bad_desc.yaml", 10, "signals.T2.rear_brake.Gain");
  // Engine torque without a drivetrain: a bike file without one (the touring bike).
  std::string no_drive = head;
  no_drive.replace(no_drive.find("sport_tourer"), 12, "touring");
  expectDescriptionError(no_drive + "  T2: {engine_torque: te, unit: N m, gear: {column: g}}\n",
                         "bad_desc.yaml", 9, "signals.T2.engine_torque");
  // A bike file that does not exist: the description's `bike` key.
  std::string missing = head;
  missing.replace(missing.find(kShippedBike), kShippedBike.size(), "no_such_bike.yaml");
  expectDescriptionError(missing + "  T2: {column: tq, unit: N m}\n", "bad_desc.yaml", 2, "bike");
  // A pulse-frequency wheel speed without the tooth count.
  std::string pulses = head;
  pulses.replace(pulses.find("{column: w2, unit: rad/s}"), 25, "{column: w2, unit: Hz}");
  expectDescriptionError(pulses + "  T2: {column: tq, unit: N m}\n", "bad_desc.yaml", 7,
                         "signals.omega2.teeth");
}

TEST(BikeFile, DrivetrainAndCalipersAreReadWithStrictRanges) {
  const motomu::BikeHardware b = motomu::BikeHardware::fromYamlFile(kShippedBike);
  ASSERT_TRUE(b.drivetrain.present());
  EXPECT_NEAR(b.drivetrain.overallRatio(1), 1.6 * 2.8 * 2.8, 1e-12);
  EXPECT_NEAR(b.drivetrain.overallRatio(6), 1.6 * 1.04 * 2.8, 1e-12);
  EXPECT_THROW(b.drivetrain.overallRatio(7), std::out_of_range);
  EXPECT_FALSE(b.brake_front.present());
  const std::string base = readTextFile(std::string(MOTOMU_DATA_DIR) + "/data/bikes/touring.yaml");
  const int n = static_cast<int>(std::count(base.begin(), base.end(), '\n'));
  auto expectBad = [&](const std::string& extra, int line_after, const std::string& key) {
    const fs::path p = writeTempFile("bad_bike.yaml", base + extra);
    try {
      motomu::BikeParameters::fromYamlFile(p.string());  // BikeHardware's keys checked too
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const motomu::InputError& e) {
      EXPECT_EQ(fs::path(e.file()).filename(), "bad_bike.yaml") << e.what();
      EXPECT_EQ(e.line(), n + line_after) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  expectBad("drivetrain:\n  primary_ratio: 0\n  gear_ratios: [2]\n  final_ratio: 3\n", 2,
            "drivetrain.primary_ratio");
  expectBad("drivetrain:\n  primary_ratio: 1.6\n  gear_ratios: [2.8, 3.0]\n  final_ratio: 3\n", 3,
            "drivetrain.gear_ratios[1]");
  expectBad("drivetrain:\n  primary_ratio: 1.6\n  gear_ratios: [-1]\n  final_ratio: 3\n", 3,
            "drivetrain.gear_ratios[0]");
  expectBad(
      "drivetrain:\n  primary_ratio: 1.6\n  gear_ratios: [2]\n  final_ratio: 3\n"
      "  efficency: 0.9\n",
      5, "drivetrain.efficency");
  expectBad(
      "drivetrain:\n  primary_ratio: 1.6\n  gear_ratios: [2]\n  final_ratio: 3\n"
      "  efficiency: 1.2\n",
      5, "drivetrain.efficiency");
  // Overall ratio 4 * 5 * 6 = 120: implausible although each part is in range.
  expectBad("drivetrain:\n  primary_ratio: 4\n  gear_ratios: [5]\n  final_ratio: 6\n", 3,
            "drivetrain.gear_ratios[0]");
  expectBad("brakes:\n  front: {piston_area: 16, pad_friction: 0.4, effective_radius: 0.14}\n", 2,
            "brakes.front.piston_area");
  expectBad(
      "brakes:\n  rear: {piston_area: 1e-3, pad_friction: 0.4, effective_radius: 0.14,\n"
      "         discs: 3}\n",
      3, "brakes.rear.discs");
  expectBad("brakes:\n  rear: {piston_area: 1e-3, pad_friction: 0.4}\n", 2,
            "brakes.rear.effective_radius");
  expectBad("brakes:\n  middle: {piston_area: 1e-3}\n", 2, "brakes.middle");
}

}  // namespace
