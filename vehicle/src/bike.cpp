/// @file bike.cpp
/// BikeParameters: validation and the strict bike YAML reader (data/bikes/*.yaml).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "motomu/core/config.hpp"
#include "motomu/vehicle/bike_hardware.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

namespace {
/// Valid ranges of the bike fields (inclusive); shared by validate() and the YAML reader.
struct FieldRange {
  const char* key;
  double BikeParameters::*field;
  double lo, hi;
  const char* unit;
};

const FieldRange kFields[] = {
    {"mass", &BikeParameters::mass, 1.0, 5000.0, "kg"},
    {"wheelbase", &BikeParameters::wheelbase, 0.3, 5.0, "m"},
    {"cg_to_rear", &BikeParameters::cg_to_rear, 0.0, 5.0, "m"},
    {"cg_height", &BikeParameters::cg_height, 0.05, 3.0, "m"},
    {"inertia_front", &BikeParameters::inertia_front, 1e-3, 20.0, "kg m^2"},
    {"inertia_rear", &BikeParameters::inertia_rear, 1e-3, 20.0, "kg m^2"},
    {"radius_front", &BikeParameters::radius_front, 0.05, 1.0, "m"},
    {"radius_rear", &BikeParameters::radius_rear, 0.05, 1.0, "m"},
    {"drag_area", &BikeParameters::drag_area, 0.0, 5.0, "m^2"},
    {"air_density", &BikeParameters::air_density, 0.0, 2.0, "kg/m^3"},
    {"rolling_resistance", &BikeParameters::rolling_resistance, 0.0, 0.2, "-"},
    {"gravity", &BikeParameters::gravity, 1.0, 30.0, "m/s^2"},
};

std::string rangeText(const FieldRange& f) {
  std::ostringstream s;
  s << "a value in [" << f.lo << ", " << f.hi << "] " << f.unit;
  return s.str();
}

/// Plausible drivetrain and caliper values (inclusive), motorcycles with a gearbox.
constexpr double kPrimaryRatio[2] = {1.0, 4.0};
constexpr double kGearRatio[2] = {0.4, 5.0};
constexpr double kFinalRatio[2] = {1.0, 6.0};
constexpr double kEfficiency[2] = {0.5, 1.0};
constexpr double kOverallRatio[2] = {1.5, 40.0};
constexpr int kMaxGears = 8;
constexpr double kPistonArea[2] = {1e-4, 5e-3};
constexpr double kPadFriction[2] = {0.1, 0.8};
constexpr double kEffectiveRadius[2] = {0.03, 0.25};

std::string inRange(const double (&r)[2], const char* unit) {
  std::ostringstream s;
  s << "a value in [" << r[0] << ", " << r[1] << "]" << (*unit ? " " : "") << unit;
  return s.str();
}

bool within(double v, const double (&r)[2]) { return std::isfinite(v) && v >= r[0] && v <= r[1]; }

/// The first problem of a drivetrain as {key, message}; key empty when it is valid.
std::pair<std::string, std::string> drivetrainProblem(const Drivetrain& d) {
  std::ostringstream m;
  if (!within(d.primary_ratio, kPrimaryRatio)) {
    m << "expected " << inRange(kPrimaryRatio, "") << ", got " << d.primary_ratio;
    return {"drivetrain.primary_ratio", m.str()};
  }
  if (!within(d.final_ratio, kFinalRatio)) {
    m << "expected " << inRange(kFinalRatio, "") << ", got " << d.final_ratio;
    return {"drivetrain.final_ratio", m.str()};
  }
  if (!within(d.efficiency, kEfficiency)) {
    m << "expected " << inRange(kEfficiency, "") << ", got " << d.efficiency;
    return {"drivetrain.efficiency", m.str()};
  }
  if (d.gear_ratios.empty() || d.gear_ratios.size() > static_cast<std::size_t>(kMaxGears)) {
    m << "expected 1 .. " << kMaxGears << " gears, got " << d.gear_ratios.size();
    return {"drivetrain.gear_ratios", m.str()};
  }
  for (std::size_t i = 0; i < d.gear_ratios.size(); ++i) {
    const double g = d.gear_ratios[i];
    const std::string key = "drivetrain.gear_ratios[" + std::to_string(i) + "]";
    if (!within(g, kGearRatio)) {
      m << "expected " << inRange(kGearRatio, "") << ", got " << g;
      return {key, m.str()};
    }
    if (i > 0 && !(g < d.gear_ratios[i - 1])) {
      m << "expected the gears in order, gear 1 first: a ratio below " << d.gear_ratios[i - 1]
        << " (gear " << i << "), got " << g;
      return {key, m.str()};
    }
    const double overall = d.primary_ratio * g * d.final_ratio;
    if (!within(overall, kOverallRatio)) {
      m << "the overall ratio of gear " << i + 1 << " (primary x gear x final = " << overall
        << ") is implausible: expected " << inRange(kOverallRatio, "");
      return {key, m.str()};
    }
  }
  return {"", ""};
}

BrakeCaliper readCaliper(const ConfigMap& brakes, const std::string& wheel) {
  const ConfigMap c = brakes.map(wheel);
  BrakeCaliper b;
  b.piston_area = c.requiredNumber("piston_area", kPistonArea[0], kPistonArea[1]);
  b.pad_friction = c.requiredNumber("pad_friction", kPadFriction[0], kPadFriction[1]);
  b.effective_radius =
      c.requiredNumber("effective_radius", kEffectiveRadius[0], kEffectiveRadius[1]);
  b.discs = c.integer("discs", 1, 1, 2);
  c.finish();
  return b;
}

/// The optional `drivetrain:` and `brakes:` blocks of bike file `map` (read from `path`).
BikeHardware readHardware(const ConfigMap& map, const std::string& path, double radius_front,
                          double radius_rear) {
  BikeHardware hw;
  if (map.has("drivetrain")) {
    const ConfigMap d = map.map("drivetrain");
    Drivetrain& t = hw.drivetrain;
    t.primary_ratio = d.requiredNumber("primary_ratio", kPrimaryRatio[0], kPrimaryRatio[1]);
    t.gear_ratios = d.numberList("gear_ratios");
    t.final_ratio = d.requiredNumber("final_ratio", kFinalRatio[0], kFinalRatio[1]);
    t.efficiency = d.number("efficiency", 1.0, kEfficiency[0], kEfficiency[1]);
    d.finish();
    const auto problem = drivetrainProblem(t);
    if (!problem.first.empty()) {
      // The line of the offending list entry (or of the list).
      const YAML::Node list = d.yaml()["gear_ratios"];
      const std::size_t open = problem.first.find('[');
      YAML::Node at = list;
      if (open != std::string::npos) {
        at = list[std::stoul(problem.first.substr(open + 1))];
      }
      ConfigMap::failAt(at, path, problem.first, problem.second);
    }
  }
  if (map.has("brakes")) {
    const ConfigMap b = map.map("brakes");
    if (b.has("front")) hw.brake_front = readCaliper(b, "front");
    if (b.has("rear")) hw.brake_rear = readCaliper(b, "rear");
    b.finish();
    if (hw.brake_front.present() && !(hw.brake_front.effective_radius < radius_front)) {
      b.map("front").fail("effective_radius", "expected below the front rolling radius " +
                                                  std::to_string(radius_front) + " m");
    }
    if (hw.brake_rear.present() && !(hw.brake_rear.effective_radius < radius_rear)) {
      b.map("rear").fail("effective_radius", "expected below the rear rolling radius " +
                                                 std::to_string(radius_rear) + " m");
    }
  }
  return hw;
}
}  // namespace

double Drivetrain::overallRatio(int gear) const {
  if (gear < 1 || gear > static_cast<int>(gear_ratios.size())) {
    throw std::out_of_range("gear " + std::to_string(gear) + ": expected 1 .. " +
                            std::to_string(gear_ratios.size()));
  }
  return primary_ratio * gear_ratios[static_cast<std::size_t>(gear - 1)] * final_ratio;
}

BrakeCaliper BrakeCaliper::assumedFront() {
  constexpr double kPi = 3.14159265358979323846;
  BrakeCaliper c;
  c.piston_area = 2.0 * kPi * 0.016 * 0.016;  // 2 x 32 mm pistons per pad
  c.pad_friction = 0.45;
  c.effective_radius = 0.140;  // 320 mm disc, pad centre 20 mm inside the rim
  c.discs = 2;
  return c;
}

BrakeCaliper BrakeCaliper::assumedRear() {
  constexpr double kPi = 3.14159265358979323846;
  BrakeCaliper c;
  c.piston_area = kPi * 0.017 * 0.017;  // one 34 mm piston
  c.pad_friction = 0.40;
  c.effective_radius = 0.105;  // 250 mm disc
  c.discs = 1;
  return c;
}

void BikeParameters::validate() const {
  for (const auto& f : kFields) {
    const double v = this->*(f.field);
    if (!std::isfinite(v) || v < f.lo || v > f.hi) {
      std::ostringstream msg;
      msg << "bike '" << name << "': " << f.key << ": expected " << rangeText(f) << ", got " << v;
      throw std::invalid_argument(msg.str());
    }
  }
  // The c.g. must lie strictly between the contact points (a > 0, b > 0).
  if (!(cg_to_rear > 0.0 && cg_to_rear < wheelbase)) {
    std::ostringstream msg;
    msg << "bike '" << name << "': cg_to_rear: expected 0 < b < wheelbase = " << wheelbase
        << " m, got " << cg_to_rear;
    throw std::invalid_argument(msg.str());
  }
}

BikeHardware BikeHardware::fromYamlFile(const std::string& path) {
  const BikeParameters bike = BikeParameters::fromYamlFile(path);  // the whole file checked
  const ConfigMap map(loadYamlFile(path), path);
  return readHardware(map, path, bike.radius_front, bike.radius_rear);
}

BikeParameters BikeParameters::fromYamlFile(const std::string& path) {
  const ConfigMap map(loadYamlFile(path), path);
  BikeParameters bike;
  bike.name = map.string("name");
  // Optional fields keep the struct defaults (air density at sea level, standard gravity).
  for (const auto& f : kFields) {
    const bool optional = std::string(f.key) == "air_density" || std::string(f.key) == "gravity";
    bike.*(f.field) = optional ? map.number(f.key, bike.*(f.field), f.lo, f.hi)
                               : map.requiredNumber(f.key, f.lo, f.hi);
  }
  // The drivetrain and brake blocks (BikeHardware) are checked with every bike file.
  readHardware(map, path, bike.radius_front, bike.radius_rear);
  map.finish();
  if (!(bike.cg_to_rear > 0.0 && bike.cg_to_rear < bike.wheelbase)) {
    std::ostringstream msg;
    msg << "expected 0 < cg_to_rear < wheelbase = " << bike.wheelbase << " m, got "
        << bike.cg_to_rear;
    map.fail("cg_to_rear", msg.str());
  }
  try {
    bike.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, "", e.what());
  }
  return bike;
}

}  // namespace motomu
