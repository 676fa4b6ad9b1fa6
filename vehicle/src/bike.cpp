/// @file bike.cpp
/// BikeParameters: validation and the strict bike YAML reader (data/bikes/*.yaml).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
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
}  // namespace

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
