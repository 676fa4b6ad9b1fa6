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

SignalSource readSignal(const ConfigMap& signals, const std::string& name, int signals_line) {
  if (!signals.has(name)) {
    std::string what = std::string("no column for the ") + signalMeaning(name) + "; expected `" +
                       name + ": {column: NAME, unit: ...}`";
    if (name == "T1") {
      what += " or the substitute `T1: {brake_pressure: NAME, unit: bar, gain: N m per bar}`";
    }
    throw InputError(signals.file(), signals_line, signals.qualified(name), what);
  }
  const ConfigMap m = signals.map(name);
  // Unknown keys first: a typo (`Gain:`) is named as such, not as a missing `gain`.
  static const char* const kKeys[] = {
      "column",        "unit", "scale", "offset", "radius", "gain", "pulses_per_revolution",
      "brake_pressure"};
  for (auto it = m.yaml().begin(); it != m.yaml().end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      std::string known;
      for (const char* k : kKeys) known += (known.empty() ? "" : ", ") + std::string(k);
      throw InputError(signals.file(), nodeLine(it->first), m.qualified(key),
                       "unknown key (known keys here: " + known + ")");
    }
  }
  SignalSource src;
  src.signal = name;
  src.line = nodeLine(m.yaml());
  const bool is_torque = name == "T1" || name == "T2";
  const bool is_wheel = name == "omega1" || name == "omega2";
  if (name == "T1" && m.has("brake_pressure")) {
    if (m.has("column")) m.fail("column", "give either column or brake_pressure, not both");
    src.brake_pressure = true;
    src.column = m.string("brake_pressure");
    src.unit = m.string("unit");
    const UnitEntry* u = findUnit(kPressureUnits, src.unit);
    if (!u) {
      m.fail("unit", "unknown pressure unit '" + src.unit + "'; expected one of " +
                         unitList(kPressureUnits));
    }
    src.factor = u->factor;
    src.gain = m.requiredNumber("gain", 1e-9, 1e9);
  } else {
    src.column = m.string("column");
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
      expected = unitList(kAngularUnits) + ", " + unitList(kPulseUnits) + " (with " +
                 "pulses_per_revolution), " + unitList(kSpeedUnits) + " (with radius)";
      if ((u = findUnit(kAngularUnits, src.unit))) {
        src.factor = u->factor;
      } else if ((u = findUnit(kPulseUnits, src.unit))) {
        if (!m.has("pulses_per_revolution")) {
          m.fail("pulses_per_revolution",
                 "unit Hz (wheel pulses) needs pulses_per_revolution (pulses per wheel turn)");
        }
        src.factor = u->factor / m.requiredNumber("pulses_per_revolution", 1.0, 1e6);
      } else if ((u = findUnit(kSpeedUnits, src.unit))) {
        if (!m.has("radius")) {
          m.fail("radius",
                 "unit " + src.unit + " (circumferential speed) needs the rolling radius in m");
        }
        src.factor = u->factor / m.requiredNumber("radius", 0.05, 2.0);
      }
    }
    if (!u) {
      m.fail("unit", "unknown unit '" + src.unit + "' for " + signalMeaning(name) +
                         "; expected one of " + expected);
    }
    if (!is_wheel) src.factor = u->factor;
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
  const ConfigMap signals = root.map("signals");
  const int signals_line = keyLine(root.yaml(), "signals");
  for (const char* name : kSignalNames) {
    f.signals.push_back(readSignal(signals, name, signals_line));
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
  std::vector<std::string_view> fields;
  std::vector<std::string> header;
  int header_line = 0;
  int time_index = -1;
  std::vector<int> index(nsig, -1);

  ImportReport rep;
  rep.samples.assign(nsig, 0);
  rep.missing.assign(nsig, 0);
  std::vector<double> held(nsig, kNaN), held_t(nsig, kNaN);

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
    for (std::size_t i = 0; i < nsig; ++i) {
      double v = held[i];
      if (!(tk - held_t[i] <= dt_hold)) {  // never seen (NaN) or held too long
        v = kNaN;
        ++rep.missing[i];
      }
      *out[i] = v;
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
      for (const SignalSource& s : format.signals) unique(s.column, s.line, "signals." + s.signal);
      time_index = find(format.time_column);
      if (time_index < 0) missing(format.time_column, format.time_line, "time.column");
      for (std::size_t i = 0; i < nsig; ++i) {
        const SignalSource& s = format.signals[i];
        index[i] = find(s.column);
        if (index[i] < 0) {
          missing(s.column, s.line,
                  "signals." + s.signal + (s.brake_pressure ? ".brake_pressure" : ".column"));
        }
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
    for (std::size_t i = 0; i < nsig; ++i) {
      const std::string_view f = fields[static_cast<std::size_t>(index[i])];
      if (isNoValue(f)) continue;
      double raw = 0.0;
      if (!parseNumber(f, &raw)) {
        throw InputError(
            csv_path, line_no, format.signals[i].column,
            "expected a number (or an empty field: no new value), got '" + std::string(f) + "'");
      }
      const SignalSource& s = format.signals[i];
      double v = s.factor * (s.scale * raw + s.offset);
      if (s.brake_pressure) v = -s.gain * v;
      if (!std::isfinite(v)) {
        throw InputError(csv_path, line_no, s.column,
                         "'" + std::string(f) + "' " + s.unit +
                             " is not finite in SI units: expected a value the log can hold");
      }
      held[i] = v;
      held_t[i] = t;
      ++rep.samples[i];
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
