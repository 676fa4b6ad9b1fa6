/// @file scenario.cpp
/// Strict scenario YAML reader (format in docs/plant.md).
#include "motomu/simulation/scenario.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/data_dir.hpp"
#include "motomu/core/path_checks.hpp"
#include "motomu/log/log.hpp"

namespace motomu {

namespace {

/// `road.surfaces` (added to / replacing the built-in surfaces) and `road.segments`; the
/// segments become the friction schedule.
void readSurfaceRoad(const ConfigMap& road, const std::string& path, Scenario* s) {
  std::map<std::string, SurfaceFriction> surfaces = builtinSurfaces();
  if (road.has("surfaces")) {
    const ConfigMap table = road.map("surfaces");
    for (const auto& kv : table.yaml()) {
      const std::string name = kv.first.as<std::string>();
      const ConfigMap entry = table.map(name);
      SurfaceFriction f;
      f.mu_dry = entry.requiredNumber("mu_dry", 1e-3, 3.0);
      f.mu_wet = entry.number("mu_wet", f.mu_dry, 1e-3, 3.0);
      f.water_scale_mm = entry.number("water_scale_mm", 0.1, 1e-6, 100.0);
      entry.finish();
      if (f.mu_wet > f.mu_dry) entry.fail("mu_wet", "must not exceed mu_dry");
      surfaces[name] = f;
    }
    table.finish();
  } else {
    road.allow("surfaces");
  }
  if (!road.has("segments")) {
    road.allow("segments");
    return;
  }
  const YAML::Node list = road.node("segments");
  if (!list.IsSequence() || list.size() == 0) {
    road.fail("segments", "expected a non-empty list of {t, surface, water_mm} entries");
  }
  std::vector<RoadSegment> segments;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = road.qualified("segments") + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) {
      ConfigMap::failAt(list[i], path, prefix, "expected a mapping {t, surface, water_mm}");
    }
    const ConfigMap entry(list[i], path, prefix);
    RoadSegment seg;
    seg.t = entry.requiredNumber("t", 0.0, s->duration);
    seg.surface = entry.string("surface", "asphalt");
    seg.water_mm = entry.number("water_mm", 0.0, 0.0, 100.0);
    entry.finish();
    if (i == 0 && seg.t != 0.0) entry.fail("t", "the first road segment must start at t = 0");
    if (i > 0 && !(seg.t > segments.back().t)) {
      entry.fail("t", "road segments must be in strictly increasing time order");
    }
    if (surfaces.find(seg.surface) == surfaces.end()) {
      std::string known;
      for (const auto& kv : surfaces) known += (known.empty() ? "" : ", ") + kv.first;
      entry.fail("surface", "unknown surface '" + seg.surface + "' (known: " + known + ")");
    }
    segments.push_back(seg);
  }
  if (!s->friction.empty()) {
    road.fail("segments", "give either the friction schedule (friction) or road segments");
  }
  s->surface = SurfaceRoad(std::move(segments), std::move(surfaces));
  s->friction = s->surface.frictionSchedule();
}

constexpr double kMaxDuration = 36000.0;            // s
constexpr double kMaxSpeed = 150.0;                 // m/s
constexpr double kMinStep = 1e-5, kMaxStep = 0.01;  // s
constexpr double kMaxScaling = 10.0;                // MF scaling factors: 0..10
constexpr double kMaxRadiusError = 0.2;             // relative

/// Reads `front_tyre_scaling` / `rear_tyre_scaling`: a map {NAME: value} of MF scaling factors.
void readTyreScaling(const ConfigMap& map, const std::string& key, const std::string& which,
                     Scenario* s) {
  if (!map.has(key)) return;
  const ConfigMap m = map.map(key);
  for (const auto& entry : m.yaml()) {
    const std::string name = entry.first.as<std::string>();
    const double value = m.number(name, 1.0, 0.0, kMaxScaling);
    try {
      s->setTyreScaling(which, name, value);
    } catch (const std::invalid_argument& e) {
      m.fail(name, e.what());
    }
  }
  m.finish();
}

/// Plant steps per sensor sample, or 0 if 1/(h rate) is not an integer (to 1e-6).
int decimationFor(double step, double rate) {
  const double ratio = 1.0 / (step * rate);
  const double n = std::round(ratio);
  if (n < 1 || std::abs(ratio - n) > 1e-6 * n) return 0;
  return static_cast<int>(n);
}

std::string requireFile(const ConfigMap& map, const std::string& key, const std::string& path) {
  if (!pathExists(path)) map.fail(key, "file not found: " + path);
  return path;
}
}  // namespace

int Scenario::decimation() const {
  const int n = decimationFor(plant.step, sensors.rate);
  if (n == 0) {
    std::ostringstream msg;
    msg << "sensors.rate: " << sensors.rate
        << " Hz does not divide the plant rate 1/step = " << 1.0 / plant.step
        << " Hz (decimation by an integer)";
    throw std::invalid_argument(msg.str());
  }
  return n;
}

double Scenario::estimatedLogBytes() const {
  const double rows = std::floor(duration * sensors.rate) + 1.0;
  return 2.0 * rows * static_cast<double>(sizeof(Sample) + sizeof(TruthSample));
}

double Scenario::memoryBudgetBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const double physical = pages > 0 && page > 0 ? static_cast<double>(pages) * page : 4e9;
  return 0.5 * physical;
}

namespace {
std::string memoryMessage(const Scenario& s) {
  std::ostringstream msg;
  msg.precision(3);
  msg << "duration " << s.duration << " s at sensors.rate " << s.sensors.rate << " Hz needs about "
      << s.estimatedLogBytes() / 1e9 << " GB for the log, more than the budget of "
      << Scenario::memoryBudgetBytes() / 1e9
      << " GB (half the physical memory): shorten the duration or lower the rate";
  return msg.str();
}
}  // namespace

void Scenario::validate() const {
  bike.validate();
  plant.validate();
  sensors.validate();
  manoeuvre.validate();
  auto fail = [](const std::string& field, const std::string& expectation, double v) {
    std::ostringstream msg;
    msg << field << ": expected " << expectation << ", got " << v;
    throw std::invalid_argument(msg.str());
  };
  if (!(std::isfinite(initial_speed) && initial_speed >= 0 && initial_speed <= kMaxSpeed)) {
    fail("initial_speed", "0 <= v <= 150 m/s", initial_speed);
  }
  if (!(std::isfinite(duration) && duration > 0 && duration <= kMaxDuration)) {
    fail("duration", "0 < duration <= 36000 s", duration);
  }
  if (!(plant.step >= kMinStep && plant.step <= kMaxStep)) {
    fail("step", "1e-5 <= step <= 0.01 s", plant.step);
  }
  (void)decimation();
  if (estimatedLogBytes() > memoryBudgetBytes()) throw std::invalid_argument(memoryMessage(*this));
  FrictionSchedule check(friction);  // validates the schedule
  TyreScalingSchedule tyre_check(tyre_schedule);
  for (const auto& [e, field] : {std::make_pair(radius_error.front, "radius_error.front"),
                                 std::make_pair(radius_error.rear, "radius_error.rear")}) {
    if (!(std::isfinite(e) && std::abs(e) <= kMaxRadiusError)) {
      fail(field, "a relative error within +-0.2", e);
    }
  }
  RoadProfile road_check(road.points());  // validates the grade profile
  if (manoeuvre.type == ManoeuvreType::kTorqueCsv &&
      manoeuvre.torque_table.endTime() < duration - 0.5 * plant.step) {
    std::ostringstream msg;
    msg << "manoeuvre.file: the torque file ends at t = " << manoeuvre.torque_table.endTime()
        << " s, before the scenario duration " << duration << " s";
    throw std::invalid_argument(msg.str());
  }
}

void Scenario::setTyreScaling(const std::string& which, const std::string& name, double value) {
  if (which != "front" && which != "rear" && which != "both") {
    throw std::invalid_argument("tyre scaling: expected the tyre front, rear or both, got '" +
                                which + "'");
  }
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper == "LMUX") {
    throw std::invalid_argument(
        "scaling factor LMUX is the road friction: set it with the friction schedule "
        "(friction: [{t, lambda_mux}])");
  }
  if (!(std::isfinite(value) && value >= 0.0 && value <= kMaxScaling)) {
    std::ostringstream msg;
    msg << "scaling factor " << upper << ": expected a value in [0, " << kMaxScaling << "], got "
        << value;
    throw std::invalid_argument(msg.str());
  }
  if (which != "rear") front_tyre.setScaling(upper, value);
  if (which != "front") rear_tyre.setScaling(upper, value);
}

void Scenario::setExcitation(double e) {
  if (!manoeuvre.usesExcitation()) {
    throw std::invalid_argument(std::string("scenario manoeuvre '") + toString(manoeuvre.type) +
                                "' has no excitation to override");
  }
  if (!(std::isfinite(e) && e >= 0.01 && e <= 1.0)) {
    std::ostringstream msg;
    msg << "excitation: expected 0.01 <= e <= 1, got " << e;
    throw std::invalid_argument(msg.str());
  }
  manoeuvre.excitation = e;
}

Scenario Scenario::defaults() {
  Scenario s;
  s.name = "defaults";
  s.bike_file = dataPath("data/bikes/sport_tourer.yaml");
  s.front_tyre_file = dataPath("data/tyres/front_120_70_ZR17.tir");
  s.rear_tyre_file = dataPath("data/tyres/rear_180_55_ZR17.tir");
  s.bike = BikeParameters::fromYamlFile(s.bike_file);
  s.front_tyre = MfTyre::fromFile(s.front_tyre_file);
  s.rear_tyre = MfTyre::fromFile(s.rear_tyre_file);
  s.validate();
  return s;
}

BikeParameters Scenario::plantBike() const {
  BikeParameters b = bike;
  if (radius_error.any()) {
    b.radius_front *= 1.0 + radius_error.front;
    b.radius_rear *= 1.0 + radius_error.rear;
  }
  return b;
}

SensorEnvironment Scenario::sensorEnvironment() const {
  SensorEnvironment e;
  e.road = road;
  e.gravity = bike.gravity;
  return e;
}

namespace {
/// Merges `src` into `target`: mappings key by key (recursively), anything else replaces.
void mergeInto(YAML::Node target, const YAML::Node& src) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string k = it->first.Scalar();
    YAML::Node t = target[k];
    if (it->second.IsMap() && t.IsDefined() && t.IsMap()) {
      mergeInto(t, it->second);
    } else {
      target[k] = YAML::Clone(it->second);
    }
  }
}

Scenario fromNode(const YAML::Node& root, const std::string& path);
}  // namespace

Scenario Scenario::fromYamlFile(const std::string& path) {
  return fromNode(loadYamlFile(path), path);
}

Scenario Scenario::fromYamlFile(const std::string& path, const YAML::Node& overrides) {
  if (!overrides.IsDefined() || overrides.IsNull()) return fromYamlFile(path);
  if (!overrides.IsMap()) {
    ConfigMap::failAt(overrides, path, "", "scenario overrides: expected a mapping");
  }
  YAML::Node root = YAML::Clone(loadYamlFile(path));
  if (!root.IsMap()) ConfigMap::failAt(root, path, "", "expected a mapping");
  mergeInto(root, overrides);
  return fromNode(root, path);
}

namespace {
Scenario fromNode(const YAML::Node& root, const std::string& path) {
  const ConfigMap map(root, path);
  Scenario s;
  s.source = path;
  s.name = map.string("name", std::filesystem::path(path).stem().string());
  s.description = map.string("description", "");
  s.bike_file =
      requireFile(map, "bike", map.path("bike", dataPath("data/bikes/sport_tourer.yaml")));
  s.front_tyre_file = requireFile(
      map, "front_tyre", map.path("front_tyre", dataPath("data/tyres/front_120_70_ZR17.tir")));
  s.rear_tyre_file = requireFile(
      map, "rear_tyre", map.path("rear_tyre", dataPath("data/tyres/rear_180_55_ZR17.tir")));
  s.initial_speed = map.number("initial_speed", s.initial_speed, 0.0, kMaxSpeed);
  s.duration = map.number("duration", s.duration, 1e-3, kMaxDuration);
  s.plant.step = map.number("step", s.plant.step, kMinStep, kMaxStep);
  s.plant.v_min = map.number("v_min", s.plant.v_min, 0.01, 10.0);
  s.plant.stop_on_lift_off = map.choice("lift_off", "clamp", {"clamp", "stop"}) == "stop";
  s.sensors = SensorOptions::fromConfig(map.map("sensors"));
  if (decimationFor(s.plant.step, s.sensors.rate) == 0) {
    const ConfigMap sensors = map.map("sensors");
    std::ostringstream msg;
    msg << "rate " << s.sensors.rate
        << " Hz must divide the plant rate 1/step = " << 1.0 / s.plant.step
        << " Hz (decimation by an integer)";
    if (sensors.has("rate")) sensors.fail("rate", msg.str());
    map.fail("step", msg.str());
  }
  if (s.estimatedLogBytes() > Scenario::memoryBudgetBytes()) {
    map.fail(map.has("duration") ? "duration" : "sensors", memoryMessage(s));
  }
  const ConfigMap manoeuvre = map.map("manoeuvre");
  s.manoeuvre = ManoeuvreOptions::fromConfig(manoeuvre);
  if (s.manoeuvre.type == ManoeuvreType::kTorqueCsv &&
      s.manoeuvre.torque_table.endTime() < s.duration - 0.5 * s.plant.step) {
    std::ostringstream msg;
    msg << "the torque file ends at t = " << s.manoeuvre.torque_table.endTime()
        << " s, before the scenario duration " << s.duration << " s";
    manoeuvre.fail("file", msg.str());
  }
  if (map.has("friction")) {
    const YAML::Node list = map.node("friction");
    if (!list.IsSequence()) {
      map.fail("friction", "expected a list of {t, lambda_mux} entries");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string prefix = "friction[" + std::to_string(i) + "]";
      if (!list[i].IsMap()) {
        ConfigMap::failAt(list[i], path, prefix, "expected a mapping {t: ..., lambda_mux: ...}");
      }
      const ConfigMap entry(list[i], path, prefix);
      FrictionStep step;
      step.t = entry.requiredNumber("t", 0.0, s.duration);
      step.lambda_mux = entry.requiredNumber("lambda_mux", 1e-3, 3.0);
      entry.finish();
      if (!s.friction.empty() && !(step.t > s.friction.back().t)) {
        entry.fail("t", "friction steps must be in strictly increasing time order");
      }
      s.friction.push_back(step);
    }
  } else {
    map.allow("friction");
  }
  if (map.has("tyre_schedule")) {
    const YAML::Node list = map.node("tyre_schedule");
    if (!list.IsSequence() || list.size() == 0) {
      map.fail("tyre_schedule", "expected a non-empty list of {t, tyre, FACTOR: value} entries");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string prefix = "tyre_schedule[" + std::to_string(i) + "]";
      if (!list[i].IsMap()) {
        ConfigMap::failAt(list[i], path, prefix, "expected a mapping {t, tyre, FACTOR: value}");
      }
      const ConfigMap entry(list[i], path, prefix);
      TyreScalingPoint p;
      p.t = entry.requiredNumber("t", 0.0, s.duration);
      p.tyre = entry.choice("tyre", "both", {"front", "rear", "both"});
      int factors = 0;
      for (const char* f : {"LKX", "LCX", "LEX", "LHX", "LVX", "LFZO"}) {
        if (!entry.has(f)) continue;
        p.factor = f;
        p.value = entry.requiredNumber(f, 0.0, 10.0);
        s.tyre_schedule.push_back(p);
        ++factors;
      }
      entry.finish();
      if (factors == 0)
        entry.fail("t", "the entry sets no scaling factor (LKX, LCX, LEX, LHX, LVX, LFZO)");
    }
    try {
      TyreScalingSchedule check(s.tyre_schedule);
    } catch (const std::invalid_argument& e) {
      map.fail("tyre_schedule", e.what());
    }
  } else {
    map.allow("tyre_schedule");
  }
  if (map.has("radius_error")) {
    const ConfigMap r = map.map("radius_error");
    s.radius_error.front = r.number("front", 0.0, -kMaxRadiusError, kMaxRadiusError);
    s.radius_error.rear = r.number("rear", 0.0, -kMaxRadiusError, kMaxRadiusError);
    r.finish();
  } else {
    map.allow("radius_error");
  }
  if (map.has("road")) {
    const ConfigMap road = map.map("road");
    std::vector<GradePoint> points;
    if (road.has("grade")) {
      const YAML::Node list = road.node("grade");
      if (!list.IsSequence()) road.fail("grade", "expected a list of {t, percent} entries");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string prefix = road.qualified("grade") + "[" + std::to_string(i) + "]";
        if (!list[i].IsMap()) {
          ConfigMap::failAt(list[i], path, prefix, "expected a mapping {t: ..., percent: ...}");
        }
        const ConfigMap entry(list[i], path, prefix);
        GradePoint p;
        p.t = entry.requiredNumber("t", 0.0, kMaxDuration);
        p.percent =
            entry.requiredNumber("percent", -RoadProfile::kMaxPercent, RoadProfile::kMaxPercent);
        entry.finish();
        if (!points.empty() && !(p.t > points.back().t)) {
          entry.fail("t", "grade points must be in strictly increasing time order");
        }
        points.push_back(p);
      }
    } else {
      road.allow("grade");
    }
    readSurfaceRoad(road, path, &s);
    road.finish();
    s.road = RoadProfile(points);
  } else {
    map.allow("road");
  }
  const int seed = map.integer("seed", 1, 0, 2147483647);
  s.seed = static_cast<std::uint64_t>(seed);
  map.allow("front_tyre_scaling");
  map.allow("rear_tyre_scaling");
  map.finish();

  s.bike = BikeParameters::fromYamlFile(s.bike_file);
  s.front_tyre = MfTyre::fromFile(s.front_tyre_file);
  s.rear_tyre = MfTyre::fromFile(s.rear_tyre_file);
  readTyreScaling(map, "front_tyre_scaling", "front", &s);
  readTyreScaling(map, "rear_tyre_scaling", "rear", &s);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, "", e.what());
  }
  return s;
}
}  // namespace

}  // namespace motomu
