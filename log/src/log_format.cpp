/// @file log_format.cpp
/// Log descriptions (strict YAML through ConfigMap) and the streaming zero-order-hold import.
#include "motomu/log/log_format.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string_view>
#include <utility>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/vehicle/bike_hardware.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A row within this time of a grid instant counts as at that instant.
constexpr double kTimeTolerance = 1e-9;

/// Half of the physical memory, bytes (the budget of the imported samples).
double importMemoryBudget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return 0.5 * (pages > 0 && page > 0 ? static_cast<double>(pages) * page : 4e9);
}

struct UnitEntry {
  const char* name;
  double factor;  ///< to SI (wheel speeds: to rad/s; pressure: to bar)
};

const UnitEntry kAccelerationUnits[] = {{"m/s^2", 1.0}, {"m/s2", 1.0}, {"g", kStandardGravity}};
const UnitEntry kTorqueUnits[] = {{"N m", 1.0},     {"Nm", 1.0},     {"N*m", 1.0},
                                  {"kN m", 1000.0}, {"kNm", 1000.0}, {"kN*m", 1000.0}};
/// Angular units (rad/s); Hz needs pulses_per_revolution, the speeds a radius.
const UnitEntry kAngularUnits[] = {
    {"rad/s", 1.0}, {"deg/s", kPi / 180.0}, {"rpm", 2.0 * kPi / 60.0}, {"rev/s", 2.0 * kPi}};
const UnitEntry kPulseUnits[] = {{"Hz", 2.0 * kPi}};
const UnitEntry kSpeedUnits[] = {{"km/h", 1.0 / 3.6}, {"m/s", 1.0}, {"mph", 0.44704}};
const UnitEntry kPressureUnits[] = {
    {"bar", 1.0}, {"Pa", 1e-5}, {"kPa", 1e-2}, {"MPa", 10.0}, {"psi", 0.0689475729}};

template <std::size_t N>
const UnitEntry* findUnit(const UnitEntry (&table)[N], const std::string& name) {
  for (const UnitEntry& u : table) {
    if (name == u.name) return &u;
  }
  return nullptr;
}

template <std::size_t N>
std::string unitList(const UnitEntry (&table)[N]) {
  std::string s;
  for (const UnitEntry& u : table) s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

int nodeLine(const YAML::Node& node) {
  return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
}

const char* const kSignalNames[] = {"T1", "T2", "ax", "omega1", "omega2"};

const char* signalMeaning(const std::string& s) {
  if (s == "T1") return "front brake torque T1";
  if (s == "T2") return "rear drive torque T2";
  if (s == "ax") return "longitudinal acceleration ax";
  if (s == "omega1") return "front wheel speed omega1";
  return "rear wheel speed omega2";
}

/// Line of `key` itself within a mapping (0 if absent).
int keyLine(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return 0;
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return nodeLine(kv.first);
  }
  return 0;
}

/// The description's bike file: its rolling radii and its drivetrain and calipers.
struct BikeFile {
  BikeParameters params;
  BikeHardware hardware;
};

/// Throws for the first key of `m` not in `keys` (before a missing required key is named: a
/// typo `Gain:` is "unknown key", not "gain missing").
template <std::size_t N>
void rejectUnknownKeys(const ConfigMap& m, const char* const (&keys)[N]) {
  for (auto it = m.yaml().begin(); it != m.yaml().end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (std::find(std::begin(keys), std::end(keys), key) == std::end(keys)) {
      std::string known;
      for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      throw InputError(m.file(), nodeLine(it->first), m.qualified(key),
                       "unknown key (known keys here: " + known + ")");
    }
  }
}

std::string numberText(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The line of `key` in `m` (of `m` itself when absent).
int lineIn(const ConfigMap& m, const std::string& key) {
  const int l = keyLine(m.yaml(), key);
  return l > 0 ? l : nodeLine(m.yaml());
}

/// A brake pressure column -> brake torque gain, N m per bar: `gain` when given, else the
/// bike file's caliper, else the documented assumption (noted in `assumptions`).
double brakeGain(const ConfigMap& m, const BikeFile* bike, bool front, std::string* origin,
                 std::vector<std::string>* assumptions, const std::string& what) {
  if (m.has("gain")) {
    *origin = "gain";
    return m.requiredNumber("gain", 1e-9, 1e9);
  }
  const BrakeCaliper* given = nullptr;
  if (bike) given = front ? &bike->hardware.brake_front : &bike->hardware.brake_rear;
  if (given && given->present()) {
    *origin = "bike";
    return given->torquePerPascal() * 1e5;
  }
  const BrakeCaliper c = front ? BrakeCaliper::assumedFront() : BrakeCaliper::assumedRear();
  *origin = "assumed";
  const double gain = c.torquePerPascal() * 1e5;
  assumptions->push_back(
      what + ": no gain and no " + (front ? "front" : "rear") + " caliper in " +
      (bike ? "the bike file" : "a bike file (no `bike:`)") + ": ASSUMED " +
      (front ? "twin 320 mm discs, 2 x 32 mm pistons per pad, pad friction 0.45, effective "
               "radius 0.140 m"
             : "one 250 mm disc, one 34 mm piston, pad friction 0.40, effective radius 0.105 m") +
      " = " + numberText(gain) + " N m per bar (docs/log_import.md)");
  return gain;
}

/// A pressure column (`brake_pressure: NAME, unit: ...`) of mapping `m`.
ChannelSource pressureChannel(const ConfigMap& m) {
  ChannelSource c;
  c.column = m.string("brake_pressure");
  c.key = m.qualified("brake_pressure");
  c.line = lineIn(m, "brake_pressure");
  c.unit = m.string("unit");
  const UnitEntry* u = findUnit(kPressureUnits, c.unit);
  if (!u) {
    m.fail("unit",
           "unknown pressure unit '" + c.unit + "'; expected one of " + unitList(kPressureUnits));
  }
  c.factor = u->factor;
  c.scale = m.number("scale", 1.0);
  c.offset = m.number("offset", 0.0);
  if (c.scale == 0.0) m.fail("scale", "must not be 0");
  return c;
}

/// T2 from engine torque: the drivetrain, the gear source and the clutch (into f->drive).
void readEngineDrive(const ConfigMap& m, const BikeFile* bike, LogFormat* f) {
  EngineDrive& d = f->drive;
  if (!bike || !bike->hardware.drivetrain.present()) {
    m.fail("engine_torque", std::string("engine torque needs the gear ratios: ") +
                                (bike ? "the bike file " + f->bike + " has no `drivetrain:`"
                                      : "no `bike:` file in the description") +
                                " (drivetrain: {primary_ratio, gear_ratios, final_ratio})");
  }
  d.used = true;
  const Drivetrain& t = bike->hardware.drivetrain;
  for (int g = 1; g <= static_cast<int>(t.gear_ratios.size()); ++g) {
    d.overall_ratios.push_back(t.overallRatio(g));
  }
  d.efficiency = t.efficiency;
  if (t.efficiency == 1.0) {
    f->assumptions.push_back(
        "T2: drivetrain efficiency 1 (lossless; `drivetrain.efficiency` "
        "in the bike file to change)");
  }
  if (!m.has("gear")) {
    m.fail("gear",
           "engine torque needs the engaged gear: gear: {column: NAME} (a gear channel, 0 = "
           "neutral) or gear: {engine_speed: NAME, unit: rpm} (inferred)");
  }
  const ConfigMap g = m.map("gear");
  static const char* const kGearKeys[] = {"column", "engine_speed", "unit",           "scale",
                                          "offset", "tolerance",    "min_wheel_speed"};
  rejectUnknownKeys(g, kGearKeys);
  if (g.has("column") == g.has("engine_speed")) {
    g.fail(g.has("column") ? "engine_speed" : "",
           "give either column (a gear channel) or engine_speed (the gear inferred), not both");
  }
  if (g.has("column")) {
    d.gear.column = g.string("column");
    d.gear.key = g.qualified("column");
    d.gear.line = lineIn(g, "column");
  } else {
    ChannelSource& e = d.engine_speed;
    e.column = g.string("engine_speed");
    e.key = g.qualified("engine_speed");
    e.line = lineIn(g, "engine_speed");
    e.unit = g.string("unit");
    const UnitEntry* u = findUnit(kAngularUnits, e.unit);
    if (!u) {
      g.fail("unit", "unknown engine speed unit '" + e.unit + "'; expected one of " +
                         unitList(kAngularUnits));
    }
    e.factor = u->factor;
    e.scale = g.number("scale", 1.0);
    e.offset = g.number("offset", 0.0);
    if (e.scale == 0.0) g.fail("scale", "must not be 0");
    d.tolerance = g.number("tolerance", 0.04, 1e-4, 0.2);
    d.min_wheel_speed = g.number("min_wheel_speed", 3.0, 0.1, 100.0);
    // Neighbouring ratios must be told apart: (1 + tol) / (1 - tol) < i_g / i_{g+1}.
    for (std::size_t i = 0; i + 1 < d.overall_ratios.size(); ++i) {
      const double gap = d.overall_ratios[i] / d.overall_ratios[i + 1];
      if (!((1.0 + d.tolerance) / (1.0 - d.tolerance) < gap)) {
        g.fail(g.has("tolerance") ? "tolerance" : "engine_speed",
               "ratio tolerance " + numberText(d.tolerance) + " cannot tell gear " +
                   std::to_string(i + 1) + " (" + numberText(d.overall_ratios[i]) + ") from gear " +
                   std::to_string(i + 2) + " (" + numberText(d.overall_ratios[i + 1]) +
                   "): expected tolerance < " + numberText((gap - 1.0) / (gap + 1.0)));
      }
    }
  }
  g.finish();
  if (m.has("clutch")) {
    const ConfigMap c = m.map("clutch");
    static const char* const kClutchKeys[] = {"column", "open_above", "open_below"};
    rejectUnknownKeys(c, kClutchKeys);
    d.clutch.column = c.string("column");
    d.clutch.key = c.qualified("column");
    d.clutch.line = lineIn(c, "column");
    if (c.has("open_above") == c.has("open_below")) {
      c.fail(c.has("open_above") ? "open_below" : "",
             "give open_above: X (open while the value is above X, e.g. 0.5 for a 0/1 switch) or "
             "open_below: X, one of them");
    }
    d.clutch_open_above = c.has("open_above");
    d.clutch_threshold = c.number(d.clutch_open_above ? "open_above" : "open_below");
    c.finish();
  }
}

SignalSource readSignal(const ConfigMap& signals, const std::string& name, int signals_line,
                        const BikeFile* bike, LogFormat* f) {
  if (!signals.has(name)) {
    std::string what = std::string("no column for the ") + signalMeaning(name) + "; expected `" +
                       name + ": {column: NAME, unit: ...}`";
    if (name == "T1") {
      what += " or the substitute `T1: {brake_pressure: NAME, unit: bar}`";
    }
    if (name == "T2") {
      what += " or the substitute `T2: {engine_torque: NAME, unit: N m, gear: ...}`";
    }
    throw InputError(signals.file(), signals_line, signals.qualified(name), what);
  }
  const ConfigMap m = signals.map(name);
  // Unknown keys first: a typo (`Gain:`) is named as such, not as a missing `gain`.
  static const char* const kKeys[] = {"column",
                                      "unit",
                                      "scale",
                                      "offset",
                                      "radius",
                                      "gain",
                                      "pulses_per_revolution",
                                      "teeth",
                                      "brake_pressure",
                                      "engine_torque",
                                      "gear",
                                      "clutch",
                                      "rear_brake"};
  rejectUnknownKeys(m, kKeys);
  // Keys of another signal's form are errors too (a gear for the front brake).
  auto only = [&](const char* key, bool allowed, const std::string& why) {
    if (!allowed && m.has(key)) m.fail(key, why);
  };
  const bool is_torque = name == "T1" || name == "T2";
  const bool is_wheel = name == "omega1" || name == "omega2";
  const bool engine = name == "T2" && m.has("engine_torque");
  const bool pressure = name == "T1" && m.has("brake_pressure");
  only("brake_pressure", name == "T1",
       name == "T2" ? "the rear brake pressure of T2 is rear_brake: {brake_pressure: NAME, unit: "
                      "bar}"
                    : "brake_pressure is a substitute of T1 only");
  only("gain", pressure, "gain belongs to brake_pressure");
  only("engine_torque", name == "T2", "engine_torque is a substitute of T2 only");
  for (const char* k : {"gear", "clutch"})
    only(k, engine, std::string(k) + " belongs to engine_torque");
  only("rear_brake", name == "T2", "rear_brake belongs to T2");
  only("radius", is_wheel, "radius belongs to wheel speeds");
  only("teeth", is_wheel, "teeth belongs to wheel speeds");
  only("pulses_per_revolution", is_wheel, "pulses_per_revolution belongs to wheel speeds");
  SignalSource src;
  src.signal = name;
  src.line = nodeLine(m.yaml());
  if (pressure || engine) {
    const char* main = pressure ? "brake_pressure" : "engine_torque";
    if (m.has("column"))
      m.fail("column", std::string("give either column or ") + main + ", not both");
  }
  if (pressure) {
    src.brake_pressure = true;
    const ChannelSource c = pressureChannel(m);
    src.column = c.column;
    src.unit = c.unit;
    src.factor = c.factor;
    src.gain = brakeGain(m, bike, true, &src.gain_origin, &f->assumptions, "T1");
  } else {
    src.column = m.string(engine ? "engine_torque" : "column");
    src.unit = m.string("unit");
    const UnitEntry* u = nullptr;
    std::string expected;
    if (is_torque) {
      u = findUnit(kTorqueUnits, src.unit);
      expected = unitList(kTorqueUnits);
    } else if (name == "ax") {
      u = findUnit(kAccelerationUnits, src.unit);
      expected = unitList(kAccelerationUnits);
    } else {
      expected = unitList(kAngularUnits) + ", " + unitList(kPulseUnits) + " (with " + "teeth), " +
                 unitList(kSpeedUnits) + " (with radius)";
      if ((u = findUnit(kAngularUnits, src.unit))) {
        src.factor = u->factor;
      } else if ((u = findUnit(kPulseUnits, src.unit))) {
        // omega = 2 pi f / teeth (one pulse per tooth of the ABS tone ring).
        if (m.has("teeth") && m.has("pulses_per_revolution")) {
          m.fail("pulses_per_revolution", "give teeth or pulses_per_revolution, not both");
        }
        const char* key = m.has("pulses_per_revolution") ? "pulses_per_revolution" : "teeth";
        if (!m.has(key)) {
          m.fail("teeth",
                 "unit Hz (wheel pulses) needs teeth (tone-ring teeth: pulses per wheel "
                 "turn; or pulses_per_revolution)");
        }
        src.factor = u->factor / m.requiredNumber(key, 1.0, 1e6);
      } else if ((u = findUnit(kSpeedUnits, src.unit))) {
        const bool front = name == "omega1";
        if (m.has("radius")) {
          src.radius = m.requiredNumber("radius", 0.05, 2.0);
        } else if (bike) {
          src.radius = front ? bike->params.radius_front : bike->params.radius_rear;
          src.radius_from_bike = true;
        } else {
          m.fail("radius", "unit " + src.unit +
                               " (circumferential speed) needs the rolling radius in m (or a "
                               "`bike:` file, whose radius is then used)");
        }
        src.factor = u->factor / src.radius;
      }
    }
    if (!u) {
      m.fail("unit", "unknown unit '" + src.unit + "' for " +
                         (engine ? std::string("the engine torque") : signalMeaning(name)) +
                         "; expected one of " + expected);
    }
    if (!is_wheel) src.factor = u->factor;
  }
  if (engine) {
    src.engine_torque = true;
    readEngineDrive(m, bike, f);
  }
  if (name == "T2" && m.has("rear_brake")) {
    const ConfigMap r = m.map("rear_brake");
    static const char* const kBrakeKeys[] = {"brake_pressure", "unit", "gain", "scale", "offset"};
    rejectUnknownKeys(r, kBrakeKeys);
    f->rear_brake = pressureChannel(r);
    f->rear_brake_gain =
        brakeGain(r, bike, false, &f->rear_brake_gain_origin, &f->assumptions, "T2 rear brake");
    r.finish();
  }
  src.scale = m.number("scale", 1.0);
  src.offset = m.number("offset", 0.0);
  if (src.scale == 0.0) m.fail("scale", "must not be 0");
  m.finish();
  return src;
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool parseDigits(std::string_view s, std::size_t pos, std::size_t count, int* out) {
  if (pos + count > s.size()) return false;
  int v = 0;
  for (std::size_t i = pos; i < pos + count; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = v;
  return true;
}

/// "YYYY-MM-DD hh:mm:ss[.fff...][Z]" (or 'T' between date and time) -> whole seconds since
/// the epoch and the fraction of a second.
bool parseTimestamp(std::string_view s, std::int64_t* seconds, double* fraction) {
  int y, mo, d, h, mi, se;
  if (!parseDigits(s, 0, 4, &y) || s.size() < 19 || s[4] != '-' || !parseDigits(s, 5, 2, &mo) ||
      s[7] != '-' || !parseDigits(s, 8, 2, &d) || (s[10] != ' ' && s[10] != 'T') ||
      !parseDigits(s, 11, 2, &h) || s[13] != ':' || !parseDigits(s, 14, 2, &mi) || s[16] != ':' ||
      !parseDigits(s, 17, 2, &se)) {
    return false;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || se > 60) return false;
  std::size_t pos = 19;
  *fraction = 0.0;
  if (pos < s.size() && s[pos] == '.') {
    const std::size_t start = pos;
    ++pos;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') ++pos;
    if (pos == start + 1) return false;
    std::string frac = "0" + std::string(s.substr(start, pos - start));
    *fraction = std::strtod(frac.c_str(), nullptr);
  }
  if (pos < s.size() && s[pos] == 'Z') ++pos;
  if (pos != s.size()) return false;
  *seconds = daysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) * 86400 +
             h * 3600 + mi * 60 + se;
  return true;
}

std::string_view trimField(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) {
    s.remove_prefix(1);
  }
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"')) {
    s.remove_suffix(1);
  }
  return s;
}

bool isNoValue(std::string_view f) {
  return f.empty() || (f.size() == 3 && (f[0] == 'n' || f[0] == 'N') &&
                       (f[1] == 'a' || f[1] == 'A') && (f[2] == 'n' || f[2] == 'N'));
}

bool parseNumber(std::string_view f, double* out) {
  const char* begin = f.data();
  const char* end = begin + f.size();
  if (begin != end && *begin == '+') ++begin;
  const auto res = std::from_chars(begin, end, *out);
  return res.ec == std::errc() && res.ptr == end && std::isfinite(*out);
}

/// Splits `line` at `delim` into `fields` (no quoting rules beyond trimming quotes).
void splitLine(std::string_view line, char delim, std::vector<std::string_view>* fields) {
  fields->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(delim, start);
    if (pos == std::string_view::npos) {
      fields->push_back(trimField(line.substr(start)));
      return;
    }
    fields->push_back(trimField(line.substr(start, pos - start)));
    start = pos + 1;
  }
}

std::string formatTime(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", t);
  return buf;
}

}  // namespace

LogFormat LogFormat::fromYamlFile(const std::string& path) {
  const ConfigMap root(loadYamlFile(path), path);
  LogFormat f;
  f.source = path;
  f.rate = root.requiredNumber("rate", 1.0, 1e6);
  f.max_hold = root.number("max_hold", 0.25, 0.0, 3600.0);
  const std::string delim = root.string("delimiter", ",");
  if (delim == "," || delim == ";" || delim == "\t" || delim == " " || delim == "|") {
    f.delimiter = delim[0];
  } else if (delim == "\\t" || delim == "tab") {
    f.delimiter = '\t';
  } else {
    root.fail("delimiter", "expected one of ',', ';', '|', ' ', tab, got '" + delim + "'");
  }
  if (!root.has("time"))
    root.fail("time", "required: time: {column: NAME, unit: s | ms | us | timestamp}");
  const ConfigMap time = root.map("time");
  f.time_line = nodeLine(time.yaml());
  f.time_column = time.string("column");
  const std::string unit = time.choice("unit", "", {"s", "ms", "us", "timestamp"});
  f.time_unit = unit == "s"    ? TimeUnit::kSeconds
                : unit == "ms" ? TimeUnit::kMilliseconds
                : unit == "us" ? TimeUnit::kMicroseconds
                               : TimeUnit::kTimestamp;
  const std::string origin = time.choice("origin", "first_row", {"first_row", "as_logged"});
  f.time_origin = origin == "as_logged" ? TimeOrigin::kAsLogged : TimeOrigin::kFirstRow;
  if (f.time_unit == TimeUnit::kTimestamp && f.time_origin == TimeOrigin::kAsLogged) {
    time.fail("origin", "a timestamp time column needs origin first_row");
  }
  time.finish();
  if (!root.has("signals")) {
    root.fail("signals",
              "required: signals: {T1: ..., T2: ..., ax: ..., omega1: ..., omega2: ...}");
  }
  // The bike file: drivetrain ratios, brake calipers and rolling radii for the conversions
  // (its own errors name it, its line and key).
  BikeFile bike;
  if (root.has("bike")) {
    f.bike = root.path("bike");
    if (!std::ifstream(f.bike)) root.fail("bike", "cannot open the bike file " + f.bike);
    bike.params = BikeParameters::fromYamlFile(f.bike);
    bike.hardware = BikeHardware::fromYamlFile(f.bike);
  }
  const ConfigMap signals = root.map("signals");
  const int signals_line = keyLine(root.yaml(), "signals");
  for (const char* name : kSignalNames) {
    f.signals.push_back(
        readSignal(signals, name, signals_line, f.bike.empty() ? nullptr : &bike, &f));
  }
  signals.finish();
  root.finish();
  return f;
}

MeasurementLog importLog(const std::string& csv_path, const LogFormat& format,
                         ImportReport* report) {
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) throw InputError(csv_path, 0, "", "cannot open file");
  std::string text;
  in.seekg(0, std::ios::end);
  text.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0, std::ios::beg);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) throw InputError(csv_path, 0, "", "read failed");
  std::string_view all(text);
  if (all.size() >= 3 && all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);

  const std::size_t nsig = format.signals.size();
  // Every column read: the five signals' own columns, then the further columns of derived
  // signals (rear brake pressure, gear or engine speed, clutch). SI on reading.
  struct Column {
    std::string name, key;
    int line = 0;
    double factor = 1.0, scale = 1.0, offset = 0.0, gain = 0.0;  // gain: brake pressure only
    const char* unit = "";
    bool gear = false, raw = false;  // gear: integer 0..N; raw: kept as written (clutch)
  };
  std::vector<Column> cols;
  for (const SignalSource& s : format.signals) {
    Column c;
    c.name = s.column;
    c.key = "signals." + s.signal +
            (s.brake_pressure  ? ".brake_pressure"
             : s.engine_torque ? ".engine_torque"
                               : ".column");
    c.line = s.line;
    c.factor = s.factor;
    c.scale = s.scale;
    c.offset = s.offset;
    c.gain = s.brake_pressure ? s.gain : 0.0;
    c.unit = s.unit.c_str();
    cols.push_back(c);
  }
  auto addColumn = [&](const ChannelSource& ch, bool gear, bool raw) {
    if (ch.column.empty()) return -1;
    Column c;
    c.name = ch.column;
    c.key = ch.key;
    c.line = ch.line;
    c.factor = ch.factor;
    c.scale = ch.scale;
    c.offset = ch.offset;
    c.unit = ch.unit.c_str();
    c.gear = gear;
    c.raw = raw;
    cols.push_back(c);
    return static_cast<int>(cols.size()) - 1;
  };
  const EngineDrive& drive = format.drive;
  const int rear_brake_col = addColumn(format.rear_brake, false, false);
  const int gear_col = drive.used ? addColumn(drive.gear, true, true) : -1;
  const int engine_speed_col = drive.used ? addColumn(drive.engine_speed, false, false) : -1;
  const int clutch_col = drive.used ? addColumn(drive.clutch, false, true) : -1;
  const int n_gears = static_cast<int>(drive.overall_ratios.size());
  const std::size_t ncol = cols.size();

  std::vector<std::string_view> fields;
  std::vector<std::string> header;
  int header_line = 0;
  int time_index = -1;
  std::vector<int> index(ncol, -1);

  ImportReport rep;
  rep.samples.assign(nsig, 0);
  rep.missing.assign(nsig, 0);
  rep.gear_samples.assign(static_cast<std::size_t>(n_gears), 0);
  std::vector<double> held(ncol, kNaN), held_t(ncol, kNaN);

  MeasurementLog log;
  // One output sample per row is the common case (grid rate = logger base rate).
  log.samples.reserve(static_cast<std::size_t>(std::count(all.begin(), all.end(), '\n')) + 1);
  const double dt_hold = format.max_hold + kTimeTolerance;
  bool have_first = false;
  double t_first = 0.0, t_prev = 0.0;
  std::int64_t ts_base = 0;  // whole seconds of the first timestamp
  int prev_line = 0;
  long long k = 0;
  auto grid = [&](long long kk) { return t_first + static_cast<double>(kk) / format.rate; };
  auto emit = [&](long long kk) {
    Sample s;
    const double tk = grid(kk);
    s.t = format.time_origin == TimeOrigin::kFirstRow ? static_cast<double>(kk) / format.rate : tk;
    double* out[5] = {&s.T1, &s.T2, &s.ax, &s.omega1, &s.omega2};
    // The held value of column i at t_k, NaN when never seen or held too long.
    auto fresh = [&](int i) {
      return tk - held_t[static_cast<std::size_t>(i)] <= dt_hold ? held[static_cast<std::size_t>(i)]
                                                                 : kNaN;
    };
    for (std::size_t i = 0; i < nsig; ++i) *out[i] = fresh(static_cast<int>(i));
    // T2 from engine torque: T2 = efficiency * i_g * T_e, NaN without a known engaged gear.
    if (drive.used && !std::isnan(s.T2)) {
      int gear = 0;
      bool flagged = false;
      if (clutch_col >= 0) {
        const double c = fresh(clutch_col);
        if (std::isnan(c)) {
          s.T2 = kNaN;
        } else if (drive.clutch_open_above ? c > drive.clutch_threshold
                                           : c < drive.clutch_threshold) {
          ++rep.clutch_open;
          flagged = true;
        }
      }
      if (!flagged && !std::isnan(s.T2)) {
        if (gear_col >= 0) {
          const double g = fresh(gear_col);
          if (std::isnan(g)) {
            s.T2 = kNaN;
          } else if (g == 0.0) {
            ++rep.neutral;
            flagged = true;
          } else {
            gear = static_cast<int>(g);
          }
        } else {
          const double we = fresh(engine_speed_col), w2 = s.omega2;
          if (std::isnan(we) || std::isnan(w2)) {
            s.T2 = kNaN;
          } else if (std::abs(w2) < drive.min_wheel_speed) {
            ++rep.slow;
            flagged = true;
          } else {
            // Nearest overall ratio: g = argmin |ln((we / w2) / i_g)|.
            const double ratio = we / w2;
            double best = std::numeric_limits<double>::infinity();
            for (int g = 1; g <= n_gears; ++g) {
              const double err =
                  std::abs(ratio / drive.overall_ratios[static_cast<std::size_t>(g - 1)] - 1.0);
              if (err < best) {
                best = err;
                gear = g;
              }
            }
            if (!(best <= drive.tolerance)) {
              ++rep.no_gear_fits;
              flagged = true;
              gear = 0;
            }
          }
        }
      }
      if (flagged) {
        s.T2 = kNaN;
      } else if (!std::isnan(s.T2)) {
        s.T2 *= drive.efficiency * drive.overall_ratios[static_cast<std::size_t>(gear - 1)];
        ++rep.gear_samples[static_cast<std::size_t>(gear - 1)];
      }
    }
    if (rear_brake_col >= 0) s.T2 -= fresh(rear_brake_col);  // NaN when missing
    for (std::size_t i = 0; i < nsig; ++i) {
      if (std::isnan(*out[i])) ++rep.missing[i];
    }
    log.samples.push_back(s);
  };
  double time_div = 1.0;
  if (format.time_unit == TimeUnit::kMilliseconds) time_div = 1e3;
  if (format.time_unit == TimeUnit::kMicroseconds) time_div = 1e6;

  int line_no = 0;
  std::size_t pos = 0;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::string_view probe = line;
    while (!probe.empty() && (probe.front() == ' ' || probe.front() == '\t'))
      probe.remove_prefix(1);
    if (probe.empty() || probe.front() == '#') continue;
    splitLine(line, format.delimiter, &fields);
    if (header_line == 0) {
      header_line = line_no;
      for (auto f : fields) header.emplace_back(f);
      auto find = [&](const std::string& name) {
        for (std::size_t i = 0; i < header.size(); ++i) {
          if (header[i] == name) return static_cast<int>(i);
        }
        return -1;
      };
      std::string columns;
      for (const auto& h : header) columns += (columns.empty() ? "" : ", ") + h;
      auto missing = [&](const std::string& column, int line, const std::string& key) {
        throw InputError(format.source, line, key,
                         "column '" + column + "' is not in the header of " + csv_path + " (line " +
                             std::to_string(header_line) + ": " + columns + ")");
      };
      // A column the format uses must be unique in the header (else which one is meant?).
      auto unique = [&](const std::string& name, int line, const std::string& key) {
        int first = -1;
        for (std::size_t i = 0; i < header.size(); ++i) {
          if (header[i] != name) continue;
          if (first >= 0) {
            throw InputError(csv_path, header_line, name,
                             "column '" + name + "' appears twice in the header (fields " +
                                 std::to_string(first + 1) + " and " + std::to_string(i + 1) +
                                 "), used by " + key + " of " + format.source + ":" +
                                 std::to_string(line) + ": expected one");
          }
          first = static_cast<int>(i);
        }
      };
      unique(format.time_column, format.time_line, "time.column");
      for (const Column& c : cols) unique(c.name, c.line, c.key);
      time_index = find(format.time_column);
      if (time_index < 0) missing(format.time_column, format.time_line, "time.column");
      for (std::size_t i = 0; i < ncol; ++i) {
        index[i] = find(cols[i].name);
        if (index[i] < 0) missing(cols[i].name, cols[i].line, cols[i].key);
      }
      continue;
    }
    if (fields.size() != header.size()) {
      throw InputError(csv_path, line_no, "",
                       "expected " + std::to_string(header.size()) +
                           " fields as in the header (line " + std::to_string(header_line) +
                           "), got " + std::to_string(fields.size()));
    }
    // Time of this row, in s after the origin.
    const std::string_view tf = fields[static_cast<std::size_t>(time_index)];
    double t = 0.0;
    if (format.time_unit == TimeUnit::kTimestamp) {
      std::int64_t sec = 0;
      double frac = 0.0;
      if (!parseTimestamp(tf, &sec, &frac)) {
        throw InputError(
            csv_path, line_no, format.time_column,
            "expected a timestamp YYYY-MM-DD hh:mm:ss[.fff], got '" + std::string(tf) + "'");
      }
      if (!have_first) ts_base = sec;
      t = static_cast<double>(sec - ts_base) + frac;
    } else {
      double raw = 0.0;
      if (!parseNumber(tf, &raw)) {
        throw InputError(csv_path, line_no, format.time_column,
                         "expected a finite time, got '" + std::string(tf) + "'");
      }
      t = raw / time_div;
    }
    have_first = true;
    if (rep.rows > 0 && !(t > t_prev)) {
      throw InputError(csv_path, line_no, format.time_column,
                       "time must increase: " + formatTime(t) + " s is not after " +
                           formatTime(t_prev) + " s of line " + std::to_string(prev_line));
    }
    if (rep.rows == 0) t_first = t;
    // Logged times kept as they are: the grid t_first + k / rate must be resolved (else equal
    // or unevenly rounded times are written, which the log reader refuses).
    if (format.time_origin == TimeOrigin::kAsLogged &&
        !(std::abs(t) * format.rate <= kMaxLoggedTimeSteps)) {
      std::ostringstream msg;
      msg << "line " << line_no << " of " << csv_path << " has t = " << formatTime(t) << " s: at "
          << format.rate << " Hz the grid steps are not resolved in double "
          << "precision (expected |t| x rate <= " << kMaxLoggedTimeSteps
          << "); use origin first_row";
      throw InputError(format.source, format.time_line, "time.origin", msg.str());
    }
    // The output's size is known from the time column before a sample is made: a log longer
    // than a day (a unit typo: `unit: s` for milliseconds) or more samples than the memory
    // budget is refused here, not after the allocation.
    if (t - t_first > kMaxLogSpanS) {
      std::ostringstream msg;
      msg << "line " << line_no << " of " << csv_path << " is " << formatTime(t - t_first)
          << " s after the first row: expected a log of at most " << kMaxLogSpanS
          << " s (24 h); is the time unit right?";
      throw InputError(format.source, format.time_line, "time.unit", msg.str());
    }
    const double grid_samples = (t - t_first) * format.rate + 1;
    if (grid_samples * static_cast<double>(sizeof(Sample)) > importMemoryBudget()) {
      std::ostringstream msg;
      msg << "line " << line_no << " of " << csv_path << " needs " << grid_samples << " samples at "
          << format.rate << " Hz (" << grid_samples * static_cast<double>(sizeof(Sample)) / 1e9
          << " GB): expected at most half of the physical memory";
      throw InputError(format.source, 0, "rate", msg.str());
    }
    // Rows far sparser than the grid (more than 1000 samples per row on average): a unit
    // or rate that does not match the column.
    if (grid_samples > 1000.0 * static_cast<double>(rep.rows + 1) + 1e6) {
      std::ostringstream msg;
      msg << "the rows up to line " << line_no << " of " << csv_path << " are "
          << formatTime((t - t_first) / static_cast<double>(rep.rows)) << " s apart on average, "
          << "more than 1000 steps of the " << format.rate
          << " Hz grid: expected a time unit and rate that match the column";
      throw InputError(format.source, format.time_line, "time.unit", msg.str());
    }
    t_prev = t;
    prev_line = line_no;
    ++rep.rows;
    while (grid(k) + kTimeTolerance < t) emit(k++);
    for (std::size_t i = 0; i < ncol; ++i) {
      const std::string_view f = fields[static_cast<std::size_t>(index[i])];
      if (isNoValue(f)) continue;
      double raw = 0.0;
      const Column& c = cols[i];
      if (!parseNumber(f, &raw)) {
        throw InputError(
            csv_path, line_no, c.name,
            "expected a number (or an empty field: no new value), got '" + std::string(f) + "'");
      }
      if (c.gear && !(raw == std::floor(raw) && raw >= 0.0 && raw <= n_gears)) {
        throw InputError(csv_path, line_no, c.name,
                         "expected a gear 0 (neutral) .. " + std::to_string(n_gears) +
                             " (the bike file's gears), got '" + std::string(f) + "'");
      }
      double v = c.raw ? raw : c.factor * (c.scale * raw + c.offset);
      if (c.gain != 0.0) v = -c.gain * v;  // T1 from front brake pressure
      if (static_cast<int>(i) == rear_brake_col) v *= format.rear_brake_gain;
      if (!std::isfinite(v)) {
        throw InputError(csv_path, line_no, c.name,
                         "'" + std::string(f) + "' " + c.unit +
                             " is not finite in SI units: expected a value the log can hold");
      }
      held[i] = v;
      held_t[i] = t;
      if (i < nsig) ++rep.samples[i];
    }
  }
  if (header_line == 0) throw InputError(csv_path, 0, "", "no header line");
  if (rep.rows == 0)
    throw InputError(csv_path, header_line, "", "no data rows after the header: expected rows");
  if (rep.rows > 0) {
    const long long last =
        static_cast<long long>(std::floor((t_prev - t_first) * format.rate + 1e-6));
    while (k <= last) emit(k++);
  }
  const double shift = format.time_origin == TimeOrigin::kFirstRow ? t_first : 0.0;
  rep.t_first = t_first - shift;
  rep.t_last = t_prev - shift;
  if (report) *report = std::move(rep);
  return log;
}

}  // namespace motomu
