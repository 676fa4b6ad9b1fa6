#pragma once
/// @file log_format.hpp
/// Importing logs as data loggers write them: a log description (YAML) says which CSV column
/// is which signal, in which unit, and how time is written; importLog() converts to SI and
/// aligns every signal on the estimator's sample grid by zero-order hold. Format and rules:
/// docs/log_import.md.

#include <string>
#include <vector>

#include "motomu/log/log.hpp"

namespace motomu {

/// How the time column is written.
enum class TimeUnit {
  kSeconds,       ///< `s`
  kMilliseconds,  ///< `ms`
  kMicroseconds,  ///< `us`
  kTimestamp,     ///< `timestamp`: ISO 8601 date and time, "2026-05-01 10:00:00.125" (or 'T')
};

/// Where t = 0 of the imported log lies.
enum class TimeOrigin {
  kFirstRow,  ///< `first_row`: t = time - time of the first data row (default)
  kAsLogged,  ///< `as_logged`: t = time as written, in s (not for timestamps)
};

/// One signal of the canonical log (t,T1,T2,ax,omega1,omega2) and the column it comes from.
/// SI value = factor(unit) * (scale * raw + offset) [+ for brake pressure: T1 = -gain * p].
struct SignalSource {
  std::string signal;           ///< "T1", "T2", "ax", "omega1", "omega2"
  std::string column;           ///< column name in the CSV header
  std::string unit;             ///< as written in the description (e.g. "km/h")
  double factor = 1.0;          ///< unit -> SI (for km/h wheel speeds: 1 / (3.6 radius))
  double scale = 1.0;           ///< applied to the raw value before the unit conversion
  double offset = 0.0;          ///< added after `scale`, in the column's unit
  bool brake_pressure = false;  ///< T1 substitute: T1 = -gain * (pressure in bar)
  double gain = 0.0;            ///< N m per bar (brake_pressure only)
  int line = 0;                 ///< line of the signal's entry in the description
};

/// A parsed log description. Keys (strict; unknown keys are errors):
///   rate: 1000                     # Hz, sample rate of the imported log (required)
///   max_hold: 0.25                 # s, longest a value is held (default 0.25)
///   delimiter: ","                 # "," (default), ";", "\t" or " " (tab and space as is)
///   time: {column: NAME, unit: s | ms | us | timestamp, origin: first_row | as_logged}
///   signals:
///     ax:     {column: NAME, unit: m/s^2 | g, scale: 1, offset: 0}
///     omega1: {column: NAME, unit: rad/s | deg/s | rpm | rev/s | Hz | km/h | m/s | mph,
///              pulses_per_revolution: N (unit Hz), radius: R (m; km/h, m/s, mph)}
///     omega2: {...same as omega1}
///     T1:     {column: NAME, unit: N m | kN m}   or   {brake_pressure: NAME,
///              unit: bar | kPa | MPa | Pa | psi, gain: G (N m per bar, > 0)}
///     T2:     {column: NAME, unit: N m | kN m}
struct LogFormat {
  std::string source;  ///< the description file
  double rate = 1000.0;
  double max_hold = 0.25;
  char delimiter = ',';
  std::string time_column;
  TimeUnit time_unit = TimeUnit::kSeconds;
  TimeOrigin time_origin = TimeOrigin::kFirstRow;
  int time_line = 0;
  std::vector<SignalSource> signals;  ///< T1, T2, ax, omega1, omega2 in this order

  /// Reads a description with the strict config reader. Throws InputError naming the file,
  /// line and key (unknown unit, missing signal: a missing torque names the channel and its
  /// substitute, missing pulses_per_revolution or radius, unknown key, bad value).
  static LogFormat fromYamlFile(const std::string& path);
};

/// Longest log importLog() accepts, s (24 h).
constexpr double kMaxLogSpanS = 86400.0;
/// With origin as_logged, the largest |t| rate of a row: beyond it the grid t_0 + k / rate is
/// not resolved in double precision (a step of 1/rate shrinks to a few units in the last
/// place, and at 1e15 s and 1 kHz to none: equal times). 1e13 keeps a step above 400 units in
/// the last place (epoch seconds, 1.8e9 s, are fine up to 5 kHz).
constexpr double kMaxLoggedTimeSteps = 1e13;

/// What importLog() did, per signal in LogFormat::signals order.
struct ImportReport {
  long rows = 0;                       ///< data rows read
  std::vector<long> samples;           ///< values read (non-empty fields) per signal
  std::vector<long> missing;           ///< output samples left NaN (before the first value or held
                                       ///< longer than max_hold) per signal
  double t_first = 0.0, t_last = 0.0;  ///< s, logged time span (origin applied)
};

/// Reads a logger CSV as `format` describes it and returns the canonical log (no truth).
///
/// Rows: a header line with the column names, then one row per time stamp; blank lines and
/// lines starting with '#' are skipped, CRLF is accepted. A field that is empty or "nan" holds
/// no new value of its column (multi-rate loggers leave the slower channels empty). Time must
/// be strictly increasing.
///
/// Alignment (zero-order hold, never into the future): the output grid is
///   t_k = t_first + k / rate,  k = 0 .. floor((t_last - t_first) rate + 1e-6)
/// and each signal at t_k is the value of its latest row with time <= t_k + 1e-9 s; it is NaN
/// (missing, the estimators predict only) before the signal's first value and when that value
/// is older than max_hold. No value is ever taken from a row after t_k.
///
/// Throws InputError naming the CSV file, line and column (missing column: the description's
/// file, line and key; non-numeric field, wrong field count, non-increasing or malformed time,
/// a value that is not finite in SI units, a used column twice in the header, no data rows).
/// Bounds, checked per row before the samples are made: a span of at most kMaxLogSpanS (the
/// description's `time.unit` named), the samples within half of the physical memory (`rate`
/// named), rows on average at most 1000 grid steps apart (`time.unit` named), and with origin
/// as_logged |t| rate <= kMaxLoggedTimeSteps (`time.origin` named).
MeasurementLog importLog(const std::string& csv_path, const LogFormat& format,
                         ImportReport* report = nullptr);

}  // namespace motomu
