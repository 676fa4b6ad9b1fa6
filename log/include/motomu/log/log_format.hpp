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
/// SI value = factor(unit) * (scale * raw + offset) [+ for brake pressure: T1 = -gain * p;
/// for engine torque: T2 = efficiency * i_g * T_e, LogFormat::drive].
struct SignalSource {
  std::string signal;           ///< "T1", "T2", "ax", "omega1", "omega2"
  std::string column;           ///< column name in the CSV header
  std::string unit;             ///< as written in the description (e.g. "km/h")
  double factor = 1.0;          ///< unit -> SI (for km/h wheel speeds: 1 / (3.6 radius))
  double scale = 1.0;           ///< applied to the raw value before the unit conversion
  double offset = 0.0;          ///< added after `scale`, in the column's unit
  bool brake_pressure = false;  ///< T1 substitute: T1 = -gain * (pressure in bar)
  double gain = 0.0;            ///< N m per bar (brake_pressure only)
  /// Where `gain` comes from (brake_pressure only): "gain" (the description), "bike" (the
  /// bike file's caliper) or "assumed" (BrakeCaliper::assumedFront(), docs/log_import.md).
  std::string gain_origin;
  bool engine_torque = false;     ///< T2 from engine torque: `column` is T_e (LogFormat::drive)
  double radius = 0.0;            ///< m, wheel speeds in km/h, m/s, mph: the radius used
  bool radius_from_bike = false;  ///< that radius is the bike file's rolling radius
  int line = 0;                   ///< line of the signal's entry in the description
};

/// A further column a signal is computed from (gear, engine speed, clutch, rear brake
/// pressure): SI = factor * (scale * raw + offset). `column` empty: not used.
struct ChannelSource {
  std::string column;  ///< CSV header name
  std::string unit;    ///< as written (empty for gear and clutch)
  std::string key;     ///< the description's key naming it ("signals.T2.gear.column")
  double factor = 1.0, scale = 1.0, offset = 0.0;
  int line = 0;  ///< line of that key in the description
};

/// Drive torque from engine torque (`signals.T2.engine_torque`), the engaged gear and the
/// bike file's drivetrain:
///   T_2 = efficiency * i_g * T_e - gain_rear * p_rear,  i_g = primary * gear_g * final.
/// The gear is the gear channel (0 = neutral) or inferred from engine speed / rear wheel
/// speed: g = argmin_g |(omega_e / omega_2) / i_g - 1|, accepted when that is <= tolerance and
/// |omega_2| >= min_wheel_speed. T_2 is NaN (flagged, ImportReport) in neutral, when no ratio
/// fits, below min_wheel_speed and while the clutch channel says open.
struct EngineDrive {
  bool used = false;                   ///< T2 is computed from engine torque
  std::vector<double> overall_ratios;  ///< i_g, gear 1 first
  double efficiency = 1.0;             ///< crank -> wheel torque efficiency
  ChannelSource gear;                  ///< gear channel (column empty: gear inferred)
  ChannelSource engine_speed;          ///< rad/s (column empty: gear channel)
  double tolerance = 0.04;             ///< relative, ratio match for the inferred gear
  double min_wheel_speed = 3.0;        ///< rad/s, below: no gear inferred
  ChannelSource clutch;                ///< clutch channel (column empty: none)
  double clutch_threshold = 0.5;       ///< raw value of the clutch channel
  bool clutch_open_above = true;       ///< open when raw > threshold (else when raw < threshold)
};

/// A parsed log description. Keys (strict; unknown keys are errors):
///   rate: 1000                     # Hz, sample rate of the imported log (required)
///   max_hold: 0.25                 # s, longest a value is held (default 0.25)
///   delimiter: ","                 # "," (default), ";", "\t" or " " (tab and space as is)
///   bike: FILE                     # bike YAML: drivetrain, calipers, radii (optional)
///   time: {column: NAME, unit: s | ms | us | timestamp, origin: first_row | as_logged}
///   signals:
///     ax:     {column: NAME, unit: m/s^2 | g, scale: 1, offset: 0}
///     omega1: {column: NAME, unit: rad/s | deg/s | rpm | rev/s | Hz | km/h | m/s | mph,
///              teeth: N (unit Hz; or pulses_per_revolution), radius: R (m; km/h, m/s, mph;
///              default the bike file's)}
///     omega2: {...same as omega1}
///     T1:     {column: NAME, unit: N m | kN m}   or   {brake_pressure: NAME,
///              unit: bar | kPa | MPa | Pa | psi, gain: G (N m per bar, > 0; default from the
///              bike file's front caliper, else assumed)}
///     T2:     {column: NAME, unit: N m | kN m}   or   {engine_torque: NAME, unit: N m,
///              gear: {column: NAME} | {engine_speed: NAME, unit: rpm, tolerance: 0.04,
///              min_wheel_speed: 3}, clutch: {column: NAME, open_above: X | open_below: X}},
///              either with rear_brake: {brake_pressure: NAME, unit: bar, gain: G}
struct LogFormat {
  std::string source;  ///< the description file
  std::string bike;    ///< the bike file (empty: none)
  double rate = 1000.0;
  double max_hold = 0.25;
  char delimiter = ',';
  std::string time_column;
  TimeUnit time_unit = TimeUnit::kSeconds;
  TimeOrigin time_origin = TimeOrigin::kFirstRow;
  int time_line = 0;
  std::vector<SignalSource> signals;   ///< T1, T2, ax, omega1, omega2 in this order
  EngineDrive drive;                   ///< T2 from engine torque (drive.used)
  ChannelSource rear_brake;            ///< T2 -= rear_brake_gain * p (bar); column empty: none
  double rear_brake_gain = 0.0;        ///< N m per bar
  std::string rear_brake_gain_origin;  ///< "gain", "bike" or "assumed" (as SignalSource)
  /// What the import presumes beyond the files (default calipers, lossless drivetrain), one
  /// line each, for the import's summary.
  std::vector<std::string> assumptions;

  /// Reads a description with the strict config reader (and its bike file). Throws
  /// InputError naming the file, line and key (unknown unit, missing signal: a missing torque
  /// names the channel and its substitute, missing pulses_per_revolution or radius, unknown
  /// key, bad value, engine torque without a drivetrain, a ratio tolerance wider than half
  /// the gap between two gears).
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
  /// Engine-torque T2 only: samples left NaN because the gear channel said neutral (0), no
  /// gear ratio fitted engine speed / wheel speed, the rear wheel was slower than
  /// min_wheel_speed, or the clutch channel said open (each sample counted once, in this
  /// order of precedence: clutch, neutral, slow, no fit). Also counted in missing[T2].
  long clutch_open = 0, neutral = 0, slow = 0, no_gear_fits = 0;
  std::vector<long> gear_samples;  ///< samples with T2 computed, per gear (index 0 = gear 1)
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
/// Derived signals (brake pressure, engine torque with the gear, the clutch, a rear brake
/// pressure) are computed at t_k from the held values of their columns; a missing one makes
/// the signal missing.
///
/// Throws InputError naming the CSV file, line and column (missing column: the description's
/// file, line and key; non-numeric field, wrong field count, non-increasing or malformed time,
/// a value that is not finite in SI units, a used column twice in the header, no data rows, a
/// gear channel value that is not an integer 0 .. number of gears).
/// Bounds, checked per row before the samples are made: a span of at most kMaxLogSpanS (the
/// description's `time.unit` named), the samples within half of the physical memory (`rate`
/// named), rows on average at most 1000 grid steps apart (`time.unit` named), and with origin
/// as_logged |t| rate <= kMaxLoggedTimeSteps (`time.origin` named).
MeasurementLog importLog(const std::string& csv_path, const LogFormat& format,
                         ImportReport* report = nullptr);

}  // namespace motomu
