#pragma once
/// @file signal_io.hpp
/// Sensor recordings in and out, streamed in blocks: WAV (any format libsndfile reads, first
/// channel, at the file's rate) and CSV `t,voltage` (s, V; the rate from the time column). Plus
/// the side files: TRUTH.csv (`t,water_height_mm,speed,gear`) and speed traces (`t,speed`).

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace motomu::wetness {

/// Largest plausible sample magnitude, V: a sample beyond it (after --volts-per-unit) is read as
/// NaN, i.e. flagged like a non-finite one (no band power, spectrum or class is computed from it).
constexpr double kMaxSampleV = 1e6;
/// The sample rates a recording may have, Hz (a CSV's from its first step; a WAV's header).
constexpr double kMinSampleRateHz = 1000, kMaxSampleRateHz = 1e6;
/// The range of `volts_per_unit`.
constexpr double kMinVoltsPerUnit = 1e-9, kMaxVoltsPerUnit = 1e9;

/// A recording opened for block reads. @throws InputError (file, line, what was expected).
class SignalReader {
 public:
  /// `volts_per_unit` scales the samples (libsndfile maps integer WAV to [-1, 1)).
  /// @throws InputError (key `--volts-per-unit`) outside [kMinVoltsPerUnit, kMaxVoltsPerUnit].
  explicit SignalReader(const std::string& path, double volts_per_unit = 1.0);
  ~SignalReader();
  SignalReader(const SignalReader&) = delete;
  SignalReader& operator=(const SignalReader&) = delete;
  double sampleRate() const;
  /// Reads up to n samples; returns how many (0 at the end). @throws InputError on bad rows.
  std::size_t read(double* out, std::size_t n);
  const std::string& path() const;
  /// Samples read so far.
  std::size_t position() const;
  /// At least the number of samples in the file: a WAV's frame count; for a CSV the file size
  /// over 4 bytes (the shortest row "t,v\n"). Known before anything is read.
  std::size_t sampleCountBound() const;
  /// Integer-format WAV: full scale reached means clipped (|x| >= 1 - 2^-15 before scaling).
  bool hasFullScale() const;
  double fullScaleV() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class SignalFormat { kWavFloat, kCsv };
/// From the file name: .wav -> float WAV, .csv -> CSV; @throws InputError otherwise.
SignalFormat signalFormatFromPath(const std::string& path);

/// Writes a recording block by block.
class SignalWriter {
 public:
  SignalWriter(const std::string& path, double sample_rate);
  ~SignalWriter();
  SignalWriter(const SignalWriter&) = delete;
  SignalWriter& operator=(const SignalWriter&) = delete;
  void write(const double* x, std::size_t n);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A `t,speed` (s, m/s) trace read forward only (any further columns are ignored, so TRUTH.csv
/// works); speed(t) interpolates linearly, holding the end values for up to kSpeedHoldS; every
/// speed must lie in [0, kMaxSpeedMps] (classifier.hpp), else InputError with line and key.
class SpeedTrace {
 public:
  /// How long the first and last values are held before and after the trace, s.
  static constexpr double kSpeedHoldS = 1.0;
  explicit SpeedTrace(const std::string& path);
  ~SpeedTrace();
  /// Speed at t, NaN more than kSpeedHoldS before the first row or after the last one (the trace
  /// does not cover t); t must not decrease between calls (@throws std::logic_error otherwise).
  double at(double t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A TRUTH.csv (`t,water_height_mm,speed,gear`) read forward only: the row with the largest
/// time <= t (the first row before it). Ranges (InputError with line and key otherwise):
/// water height [0, 1000] mm, speed [0, kMaxSpeedMps], gear an integer in [0, 20].
class TruthTrace {
 public:
  explicit TruthTrace(const std::string& path);
  ~TruthTrace();
  struct Row {
    double t, water_mm, speed_mps;
    int gear;
  };
  const Row& at(double t);
  /// Rows are available after t.
  bool covers(double t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motomu::wetness
