/// @file fuzz_signal.cpp
/// The wetness sensor's recordings and side files: the first input byte chooses the reader
/// (low two bits: a signal read as .wav (libsndfile), a signal read as .csv (t,voltage), a
/// speed trace (t,speed) or a truth trace (t,water_height_mm,speed,gear); bit 2: a
/// --volts-per-unit of 1e9 instead of 1), the rest is the file. Only InputError may leave
/// them. An accepted signal has a sample rate in [kMinSampleRateHz, kMaxSampleRateHz] and
/// serves samples that are NaN (flagged) or finite with |x| <= kMaxSampleV, never more than
/// sampleCountBound(); a speed trace gives NaN or a speed in [0, kMaxSpeedMps]; a truth trace
/// gives rows in its documented ranges with non-decreasing times.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "motomu/core/error.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/signal_io.hpp"

namespace mw = motomu::wetness;

namespace {

void readSignal(const std::string& path, double volts_per_unit) {
  mw::SignalReader r(path, volts_per_unit);
  if (!(r.sampleRate() >= mw::kMinSampleRateHz && r.sampleRate() <= mw::kMaxSampleRateHz))
    std::abort();
  std::vector<double> buf(512);
  std::size_t total = 0, n;
  while ((n = r.read(buf.data(), buf.size())) > 0) {
    if (n > buf.size()) std::abort();
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isnan(buf[i]) && !(std::abs(buf[i]) <= mw::kMaxSampleV)) std::abort();
    total += n;
    if (r.position() != total) std::abort();
  }
  if (total > r.sampleCountBound()) std::abort();
}

// Query times: forward only, from before any plausible trace start to far after it.
constexpr double kQueryTimes[] = {-1e12, -10, -1, 0, 1e-3, 0.5, 1, 1.5, 2, 5, 10, 100, 1e4, 1e8};

void readSpeed(const std::string& path) {
  mw::SpeedTrace trace(path);
  for (double t : kQueryTimes) {
    const double v = trace.at(t);
    if (!std::isnan(v) && !(v >= 0 && v <= mw::kMaxSpeedMps)) std::abort();
  }
}

void readTruth(const std::string& path) {
  mw::TruthTrace truth(path);
  double t_prev = -INFINITY;
  for (double t : kQueryTimes) {
    const mw::TruthTrace::Row& row = truth.at(t);
    if (!std::isfinite(row.t) || row.t < t_prev) std::abort();
    if (!(row.water_mm >= 0 && row.water_mm <= 1000)) std::abort();
    if (!(row.speed_mps >= 0 && row.speed_mps <= mw::kMaxSpeedMps)) std::abort();
    if (row.gear < 0 || row.gear > 20) std::abort();
    t_prev = row.t;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const unsigned kind = data[0] & 3u;
  const double volts_per_unit = (data[0] & 4u) ? 1e9 : 1.0;
  static const char* const kNames[] = {"fuzz_signal.wav", "fuzz_signal.csv", "fuzz_speed.csv",
                                       "fuzz_truth.csv"};
  const std::string path = motomu::fuzz::writeInput(data + 1, size - 1, kNames[kind]);
  try {
    if (kind <= 1)
      readSignal(path, volts_per_unit);
    else if (kind == 2)
      readSpeed(path);
    else
      readTruth(path);
  } catch (const motomu::InputError&) {
  }
  return 0;
}
