/// @file fuzz_wetness_model.cpp
/// The wetness model reader (WetnessModel::fromYamlFile, `wetness classify --model`) on
/// arbitrary text, and the classification of a short synthetic signal with a model it accepts.
/// Only InputError may leave the reader. An accepted model has finite numbers in its
/// documented ranges and builds a StreamingClassifier at some rate a recording may have
/// (kMinSampleRateHz .. kMaxSampleRateHz). The signal: one analysis window plus two hops of
/// seeded noise at the lowest such rate (2.5 times the band's upper edge if possible), its
/// amplitude (1e-6 .. 1e5 V) and speed (in and around the model's speeds) chosen by a hash of
/// the input; skipped for windows over 2^16 samples. Every window with a class (ok,
/// speed_out_of_range) has a finite band power, a class, a confidence in (0, 1], a water
/// probability in [0, 1] and a water height inside its class; a window without one has class
/// unknown; times are finite and increasing.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "motomu/core/error.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/signal_io.hpp"

namespace mw = motomu::wetness;

namespace {

bool finite(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

void checkModel(const mw::WetnessModel& m) {
  const mw::AnalysisOptions& a = m.analysis;
  if (!finite({a.segment_s, a.overlap, a.window_s, a.hop_s, a.constant_tolerance_v, a.clip_fraction,
               m.band_lo_hz, m.band_hi_hz, m.speed_ref_mps, m.speed_min_mps, m.speed_trained_lo_mps,
               m.speed_trained_hi_mps, m.height_coeffs[0], m.height_coeffs[1], m.height_coeffs[2]}))
    std::abort();
  for (const auto& law : m.classes)
    if (!finite({law.intercept_db, law.slope_db, law.sigma_db}) || !(law.sigma_db > 0))
      std::abort();
  if (!(m.band_lo_hz >= 0 && m.band_hi_hz > m.band_lo_hz)) std::abort();
  if (!(m.speed_ref_mps > 0) || !(m.speed_trained_hi_mps >= m.speed_trained_lo_mps)) std::abort();
  try {
    a.validate();
  } catch (const std::invalid_argument&) {
    std::abort();  // accepted by the reader, refused by the analysis
  }
}

uint64_t hashOf(const uint8_t* data, size_t size) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

void classify(const mw::WetnessModel& model, uint64_t h) {
  // The lowest rate a recording may have that carries the band (with a margin, if there is
  // room below kMaxSampleRateHz).
  if (!(2 * model.band_hi_hz <= mw::kMaxSampleRateHz)) std::abort();  // no recording carries it
  const double fs = std::max(mw::kMinSampleRateHz,
                             std::min(mw::kMaxSampleRateHz, std::ceil(2.5 * model.band_hi_hz)));
  const double window_samples = model.analysis.window_s * fs;
  if (window_samples > 65536) return;  // too slow for a fuzz execution
  std::unique_ptr<mw::StreamingClassifier> clf;
  try {
    clf = std::make_unique<mw::StreamingClassifier>(model, fs);
  } catch (const std::invalid_argument&) {
    std::abort();  // accepted by the reader, refused at a rate that carries the band
  }
  const double amplitude = std::pow(10.0, static_cast<double>(h % 12) - 6.0);
  const double lo = model.speed_trained_lo_mps, hi = model.speed_trained_hi_mps;
  const double speeds[] = {0.5 * (lo + hi), lo, hi, model.speed_min_mps, 0.5, 100.0, 150.0};
  const double speed = speeds[(h >> 8) % 7];
  const std::size_t n = static_cast<std::size_t>(window_samples + 2 * model.analysis.hop_s * fs +
                                                 2 * model.analysis.segment_s * fs + 16);
  std::vector<double> x(n);
  uint64_t s = h | 1;
  for (double& v : x) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    v = amplitude * (static_cast<double>(s >> 11) * 0x1.0p-53 * 2.0 - 1.0);
  }
  std::vector<mw::WetnessEstimate> est;
  clf->push(x.data(), x.size(), speed, est);
  double t_prev = -INFINITY;
  for (const mw::WetnessEstimate& e : est) {
    if (!std::isfinite(e.t) || !(e.t > t_prev)) std::abort();
    t_prev = e.t;
    if (std::isnan(e.band_power_db) && e.status != mw::SignalStatus::kNonFinite) std::abort();
    if (!mw::hasClass(e.status)) {
      if (e.road_class != mw::RoadClass::kUnknown) std::abort();
      continue;
    }
    if (e.road_class == mw::RoadClass::kUnknown || !std::isfinite(e.band_power_db)) std::abort();
    if (!(e.confidence > 0 && e.confidence <= 1)) std::abort();
    if (!(e.water_probability >= 0 && e.water_probability <= 1)) std::abort();
    if (e.road_class == mw::RoadClass::kDry) {
      if (e.water_mm != 0) std::abort();
    } else if (!(e.water_mm >= mw::classLowerMm(e.road_class) &&
                 e.water_mm <= mw::classUpperMm(e.road_class))) {
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = motomu::fuzz::writeInput(data, size, "fuzz_model.yaml");
  mw::WetnessModel model;
  try {
    model = mw::WetnessModel::fromYamlFile(path);
  } catch (const motomu::InputError&) {
    return 0;
  }
  checkModel(model);
  classify(model, hashOf(data, size));
  return 0;
}
