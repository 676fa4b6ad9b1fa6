/// @file classifier.cpp
/// Window band powers, the class laws, the model file and the trainer.
#include "motomu/wetness/classifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/wetness/signal_io.hpp"

namespace motomu::wetness {

namespace {
const char* kClassNames[] = {"dry", "damp", "wet", "ponding", "unknown"};
constexpr double kClassEdgesMm[] = {0.0, 0.01, 0.2, 1.0, 50.0};
/// A band is at least this times 1 / segment_s wide (the widest bin: 1.07 / segment_s).
constexpr double kMinBandBins = 1.1;
}  // namespace

const char* toString(RoadClass c) { return kClassNames[static_cast<int>(c)]; }

RoadClass roadClassFromString(const std::string& s) {
  for (int i = 0; i <= 4; ++i)
    if (s == kClassNames[i]) return static_cast<RoadClass>(i);
  throw std::invalid_argument("expected a class dry, damp, wet, ponding or unknown, got '" + s +
                              "'");
}

RoadClass classOfWaterHeight(double h) {
  if (h < kClassEdgesMm[1]) return RoadClass::kDry;
  if (h < kClassEdgesMm[2]) return RoadClass::kDamp;
  if (h < kClassEdgesMm[3]) return RoadClass::kWet;
  return RoadClass::kPonding;
}
double classLowerMm(RoadClass c) { return kClassEdgesMm[static_cast<int>(c)]; }
double classUpperMm(RoadClass c) { return kClassEdgesMm[static_cast<int>(c) + 1]; }

const char* toString(SignalStatus s) {
  switch (s) {
    case SignalStatus::kOk:
      return "ok";
    case SignalStatus::kNonFinite:
      return "non_finite";
    case SignalStatus::kConstant:
      return "constant";
    case SignalStatus::kClipped:
      return "clipped";
    case SignalStatus::kLowSpeed:
      return "low_speed";
    case SignalStatus::kSpeedOutOfRange:
      return "speed_out_of_range";
    case SignalStatus::kBadSpeed:
      return "bad_speed";
  }
  return "?";
}

bool hasClass(SignalStatus s) {
  return s == SignalStatus::kOk || s == SignalStatus::kSpeedOutOfRange;
}

SegmentOptions AnalysisOptions::segmentOptions(double fs) const {
  SegmentOptions o;
  o.segment = std::max<std::size_t>(8, static_cast<std::size_t>(std::llround(segment_s * fs)));
  o.overlap = overlap;
  o.window = window;
  o.detrend = Detrend::kConstant;
  return o;
}

void AnalysisOptions::validate() const {
  if (!(segment_s > 0)) throw std::invalid_argument("segment_s: expected > 0 s");
  if (!(overlap >= 0 && overlap < 1)) throw std::invalid_argument("overlap: expected [0, 1)");
  if (!(window_s > 0)) throw std::invalid_argument("window_s: expected > 0 s");
  if (!(hop_s > 0 && hop_s <= window_s))
    throw std::invalid_argument("hop_s: expected 0 < hop_s <= window_s");
  if (!(clip_fraction > 0 && clip_fraction <= 1))
    throw std::invalid_argument("clip_fraction: expected (0, 1]");
}

// --------------------------------------------------------------------------------------------

struct WindowAnalyzer::Impl {
  AnalysisOptions opt;
  double fs;
  SegmentSpectra spectra;
  std::vector<std::array<std::size_t, 2>> bins;  // [k_lo, k_hi)
  std::size_t per_window, per_hop, nb;
  // ring of segment results
  std::vector<double> ring_power;  // per_window x nb
  std::vector<double> ring_speed;
  std::vector<SignalStatus> ring_status;
  std::size_t segments = 0, since_emit = 0;
  double speed = 0;
  Impl(const AnalysisOptions& o, double rate)
      : opt(o), fs(rate), spectra(o.segmentOptions(rate), rate) {}
};

WindowAnalyzer::WindowAnalyzer(const AnalysisOptions& options, double sample_rate,
                               std::vector<std::array<double, 2>> bands) {
  options.validate();
  impl_ = std::make_unique<Impl>(options, sample_rate);
  Impl& s = *impl_;
  const double df = s.spectra.binWidth();
  for (const auto& b : bands) {
    if (!(b[0] >= 0 && b[1] > b[0] && b[1] <= sample_rate / 2 + 1e-9)) {
      std::ostringstream m;
      m << "band [" << b[0] << ", " << b[1]
        << ") Hz: expected 0 <= lo < hi <= fs/2 = " << sample_rate / 2 << " Hz";
      throw std::invalid_argument(m.str());
    }
    const auto lo = static_cast<std::size_t>(std::ceil(b[0] / df - 1e-9));
    auto hi = static_cast<std::size_t>(std::ceil(b[1] / df - 1e-9));
    hi = std::min(hi, s.spectra.bins());
    if (hi <= lo) throw std::invalid_argument("band narrower than one frequency bin");
    s.bins.push_back({lo, hi});
  }
  s.nb = s.bins.size();
  const double seg_hop = static_cast<double>(s.spectra.options().hop()) / sample_rate;
  s.per_window =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(options.window_s / seg_hop)));
  s.per_hop = std::max<std::size_t>(
      1, std::min(s.per_window, static_cast<std::size_t>(std::llround(options.hop_s / seg_hop))));
  s.ring_power.assign(s.per_window * s.nb, 0.0);
  s.ring_speed.assign(s.per_window, 0.0);
  s.ring_status.assign(s.per_window, SignalStatus::kOk);
}

WindowAnalyzer::~WindowAnalyzer() = default;
std::size_t WindowAnalyzer::segmentsPerWindow() const { return impl_->per_window; }
std::size_t WindowAnalyzer::segmentsPerHop() const { return impl_->per_hop; }
double WindowAnalyzer::windowSeconds() const {
  const Impl& s = *impl_;
  return static_cast<double>((s.per_window - 1) * s.spectra.options().hop() +
                             s.spectra.options().segment) /
         s.fs;
}

namespace {
SignalStatus segmentStatus(const double* x, std::size_t n, const AnalysisOptions& o) {
  double lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return SignalStatus::kNonFinite;
    lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
  }
  if (hi - lo <= o.constant_tolerance_v) return SignalStatus::kConstant;
  if (o.full_scale_v > 0) {
    const double fs = o.full_scale_v * (1 - 1.0 / 32768);
    std::size_t at = 0;
    for (std::size_t i = 0; i < n; ++i) at += std::abs(x[i]) >= fs;
    if (at >= 1) return SignalStatus::kClipped;  // a sample at full scale was cut off
  }
  // flat tops: samples stuck at the segment's extremes in runs of >= 3
  std::size_t stuck = 0, run = 0, longest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool at = x[i] == lo || x[i] == hi;
    stuck += at;
    run = at && i > 0 && x[i] == x[i - 1] ? run + 1 : (at ? 1 : 0);
    longest = std::max(longest, run);
  }
  if (longest >= 3 && static_cast<double>(stuck) >= o.clip_fraction * static_cast<double>(n))
    return SignalStatus::kClipped;
  return SignalStatus::kOk;
}

int severity(SignalStatus s) {
  switch (s) {
    case SignalStatus::kNonFinite:
      return 3;
    case SignalStatus::kConstant:
      return 2;
    case SignalStatus::kClipped:
      return 1;
    default:
      return 0;
  }
}
}  // namespace

void WindowAnalyzer::push(const double* x, std::size_t n, double speed_mps,
                          std::vector<WindowFeatures>& out) {
  Impl& s = *impl_;
  s.speed = speed_mps;
  const double df = s.spectra.binWidth();
  s.spectra.push(x, n, [&](const double* psd, const double* samples, std::size_t end) {
    const std::size_t slot = s.segments % s.per_window;
    SignalStatus st = segmentStatus(samples, s.spectra.options().segment, s.opt);
    for (std::size_t b = 0; b < s.nb; ++b) {
      double p = 0;
      if (psd)
        for (std::size_t k = s.bins[b][0]; k < s.bins[b][1]; ++k) p += psd[k];
      s.ring_power[slot * s.nb + b] = psd ? p * df : std::numeric_limits<double>::quiet_NaN();
    }
    s.ring_speed[slot] = s.speed;
    s.ring_status[slot] = psd ? st : SignalStatus::kNonFinite;
    ++s.segments, ++s.since_emit;
    if (s.segments < s.per_window || s.since_emit < s.per_hop) return;
    s.since_emit = 0;
    WindowFeatures w;
    w.t = static_cast<double>(end) / s.fs;
    w.band_power_v2.assign(s.nb, 0.0);
    double v = 0;
    for (std::size_t j = 0; j < s.per_window; ++j) {
      v += s.ring_speed[j];
      if (severity(s.ring_status[j]) > severity(w.status)) w.status = s.ring_status[j];
      for (std::size_t b = 0; b < s.nb; ++b) w.band_power_v2[b] += s.ring_power[j * s.nb + b];
    }
    const double m = static_cast<double>(s.per_window);
    w.speed_mps = v / m;
    for (double& p : w.band_power_v2) p /= m;
    out.push_back(std::move(w));
  });
}

// --------------------------------------------------------------------------------------------

WetnessModel::Decision WetnessModel::decide(double p_db, double v) const {
  const double x = std::log10(std::max(v, 1e-3) / speed_ref_mps);
  double best = -1e300, logl[kRoadClasses];
  int arg = -1;
  for (std::size_t c = 0; c < kRoadClasses; ++c) {
    const ClassLaw& law = classes[c];
    if (law.windows == 0) {
      logl[c] = -1e300;
      continue;
    }
    const double z = (p_db - (law.intercept_db + law.slope_db * x)) / law.sigma_db;
    logl[c] = -0.5 * z * z - std::log(law.sigma_db);
    if (logl[c] > best) best = logl[c], arg = static_cast<int>(c);
  }
  // A non-finite band power or speed leaves no class (the caller flags the window).
  if (arg < 0) return {RoadClass::kUnknown, 0.0, 0.0, 0.0};
  double sum = 0;
  for (std::size_t c = 0; c < kRoadClasses; ++c)
    if (classes[c].windows) sum += std::exp(logl[c] - best);
  // Posterior of water of any class: 1 - P(dry) (a class without windows has none).
  const auto dry = static_cast<std::size_t>(RoadClass::kDry);
  const double p_dry = classes[dry].windows ? std::exp(logl[dry] - best) / sum : 0.0;
  Decision d{static_cast<RoadClass>(arg), 1.0 / sum, 0.0, 1.0 - p_dry};
  if (d.road_class != RoadClass::kDry) {
    const double lh = height_coeffs[0] + height_coeffs[1] * p_db + height_coeffs[2] * x;
    const double lo = classLowerMm(d.road_class), hi = classUpperMm(d.road_class);
    d.water_mm = std::clamp(std::pow(10.0, lh), lo,
                            d.road_class == RoadClass::kPonding ? hi : std::nextafter(hi, lo));
  }
  return d;
}

namespace {
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace

void WetnessModel::writeYamlFile(const std::string& path) const {
  std::ostringstream o;
  o << "# motomu wetness classifier (written by `motomu wetness train`; see docs/wetness.md).\n"
    << "# Band power P_db = 10 log10(band-integrated Welch power / 1 V^2) per analysis window;\n"
    << "# per class: P_db ~ N(intercept_db + slope_db log10(v / speed_ref_mps), sigma_db).\n"
    << "format: motomu-wetness-model-1\n"
    << "mount: " << mount << "\n"
    << "provenance: \"" << provenance << "\"\n"
    << "analysis:\n"
    << "  segment_s: " << num(analysis.segment_s) << "\n"
    << "  overlap: " << num(analysis.overlap) << "\n"
    << "  window: " << toString(analysis.window) << "\n"
    << "  window_s: " << num(analysis.window_s) << "\n"
    << "  hop_s: " << num(analysis.hop_s) << "\n"
    << "  constant_tolerance_v: " << num(analysis.constant_tolerance_v) << "\n"
    << "  clip_fraction: " << num(analysis.clip_fraction) << "\n"
    << "band_hz: [" << num(band_lo_hz) << ", " << num(band_hi_hz) << "]\n"
    << "speed_ref_mps: " << num(speed_ref_mps) << "\n"
    << "speed_min_mps: " << num(speed_min_mps) << "\n"
    << "speed_trained_mps: [" << num(speed_trained_lo_mps) << ", " << num(speed_trained_hi_mps)
    << "]\n"
    << "classes:\n";
  for (std::size_t c = 0; c < kRoadClasses; ++c) {
    const ClassLaw& l = classes[c];
    o << "  " << kClassNames[c] << ": {intercept_db: " << num(l.intercept_db)
      << ", slope_db: " << num(l.slope_db) << ", sigma_db: " << num(l.sigma_db)
      << ", windows: " << l.windows << "}\n";
  }
  o << "# log10(h / mm) = g0 + g1 P_db + g2 log10(v / speed_ref_mps)\n"
    << "water_height: [" << num(height_coeffs[0]) << ", " << num(height_coeffs[1]) << ", "
    << num(height_coeffs[2]) << "]\n";
  // Nothing is written that the reader would refuse (a NaN coefficient, a value out of range).
  try {
    fromYamlText(o.str(), path);
  } catch (const InputError& e) {
    throw InputError(
        path, 0, "--out",
        std::string("the trained model would not be readable, nothing written: ") + e.what());
  }
  writeFileAtomically(path, o.str(), "--out");
}

namespace {
WetnessModel modelFromNode(const YAML::Node& node, const std::string& path);
}  // namespace

WetnessModel WetnessModel::fromYamlFile(const std::string& path) {
  return modelFromNode(loadYamlFile(path), path);
}

WetnessModel WetnessModel::fromYamlText(const std::string& text, const std::string& name) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "invalid YAML: " + e.msg);
  }
  return modelFromNode(node, name);
}

namespace {
WetnessModel modelFromNode(const YAML::Node& node, const std::string& path) {
  const ConfigMap map(node, path);
  WetnessModel m;
  const std::string fmt = map.string("format");
  if (fmt != "motomu-wetness-model-1")
    map.fail("format", "expected 'motomu-wetness-model-1', got '" + fmt + "'");
  m.mount = map.string("mount", "");
  m.provenance = map.string("provenance", "");
  {
    const ConfigMap a = map.map("analysis");
    auto& o = m.analysis;
    o.segment_s = a.requiredNumber("segment_s", 1e-5, 10);
    o.overlap = a.number("overlap", o.overlap, 0, 0.95);
    try {
      o.window = windowFromString(a.string("window", "hann"));
    } catch (const std::invalid_argument& e) {
      a.fail("window", e.what());
    }
    o.window_s = a.requiredNumber("window_s", 1e-4, 100);
    o.hop_s = a.requiredNumber("hop_s", 1e-5, 100);
    o.constant_tolerance_v = a.number("constant_tolerance_v", o.constant_tolerance_v, 0, 1e3);
    o.clip_fraction = a.number("clip_fraction", o.clip_fraction, 1e-6, 1);
    a.finish();
    if (o.hop_s > o.window_s) a.fail("hop_s", "expected hop_s <= window_s");
    if (o.segment_s > o.window_s) a.fail("segment_s", "expected segment_s <= window_s");
  }
  const std::vector<double> band = map.numberList("band_hz");
  if (band.size() != 2 || !(band[0] >= 0 && band[1] > band[0]))
    map.fail("band_hz", "expected [lo, hi] with 0 <= lo < hi (Hz)");
  m.band_lo_hz = band[0], m.band_hi_hz = band[1];
  // A band no recording carries (above half the highest sample rate), or narrower than a
  // frequency bin fs / max(8, round(segment_s fs)) <= 1.07 / segment_s at some rate: no
  // classifier could be built from the model.
  if (!(m.band_hi_hz <= kMaxSampleRateHz / 2)) {
    std::ostringstream e;
    e << "expected an upper edge of at most " << kMaxSampleRateHz / 2
      << " Hz (half the highest sample rate a recording may have), got " << m.band_hi_hz;
    map.fail("band_hz", e.str());
  }
  if (!(m.band_hi_hz - m.band_lo_hz >= kMinBandBins / m.analysis.segment_s)) {
    std::ostringstream e;
    e << "expected a band at least " << kMinBandBins
      << " / segment_s = " << kMinBandBins / m.analysis.segment_s
      << " Hz wide (a frequency bin of the analysis segment at any rate), got "
      << m.band_hi_hz - m.band_lo_hz << " Hz";
    map.fail("band_hz", e.str());
  }
  m.speed_ref_mps = map.requiredNumber("speed_ref_mps", 0.1, 100);
  m.speed_min_mps = map.number("speed_min_mps", m.speed_min_mps, 0, 100);
  const std::vector<double> tr = map.numberList("speed_trained_mps");
  if (tr.size() != 2 || tr[1] < tr[0])
    map.fail("speed_trained_mps", "expected [lo, hi] in m/s with lo <= hi");
  m.speed_trained_lo_mps = tr[0], m.speed_trained_hi_mps = tr[1];
  const ConfigMap cl = map.map("classes");
  std::size_t trained = 0;
  for (std::size_t c = 0; c < kRoadClasses; ++c) {
    const ConfigMap l = cl.map(kClassNames[c]);
    auto& law = m.classes[c];
    law.intercept_db = l.requiredNumber("intercept_db", -400, 400);
    law.slope_db = l.requiredNumber("slope_db", -1000, 1000);
    law.sigma_db = l.requiredNumber("sigma_db", 1e-3, 100);
    law.windows = static_cast<std::size_t>(l.number("windows", 0, 0, 1e12));
    l.finish();
    trained += law.windows > 0;
  }
  cl.finish();
  if (m.classes[0].windows == 0 || trained < 2)
    map.fail("classes", "expected a trained dry class and at least one other (windows > 0)");
  const std::vector<double> g = map.numberList("water_height");
  if (g.size() != 3) map.fail("water_height", "expected [g0, g1, g2]");
  m.height_coeffs = {g[0], g[1], g[2]};
  map.finish();
  return m;
}
}  // namespace

// --------------------------------------------------------------------------------------------

StreamingClassifier::StreamingClassifier(const WetnessModel& model, double sample_rate)
    : model_(model),
      analyzer_(
          [&]() -> const AnalysisOptions& {
            if (sample_rate / 2 < model.band_hi_hz) {
              std::ostringstream m;
              m << "sample rate " << sample_rate << " Hz: expected at least 2 x the band's upper "
                << "edge = " << 2 * model.band_hi_hz << " Hz";
              throw std::invalid_argument(m.str());
            }
            return model.analysis;
          }(),
          sample_rate, {{model.band_lo_hz, model.band_hi_hz}}) {
  features_.reserve(64);
}

void StreamingClassifier::push(const double* x, std::size_t n, double speed_mps,
                               std::vector<WetnessEstimate>& out) {
  features_.clear();
  analyzer_.push(x, n, speed_mps, features_);
  for (const WindowFeatures& f : features_) {
    WetnessEstimate e;
    e.t = f.t;
    e.speed_mps = f.speed_mps;
    e.status = f.status;
    const double p = f.band_power_v2[0];
    e.band_power_db = std::isfinite(p) ? 10 * std::log10(std::max(p, 1e-300))
                                       : std::numeric_limits<double>::quiet_NaN();
    // A band power beyond floating-point range (samples near +-kMaxSampleV) has no class.
    if (e.status == SignalStatus::kOk && !std::isfinite(e.band_power_db))
      e.status = SignalStatus::kNonFinite;
    if (e.status == SignalStatus::kOk) {
      if (!(f.speed_mps >= 0 && f.speed_mps <= kMaxSpeedMps))
        e.status = SignalStatus::kBadSpeed;
      else if (!(f.speed_mps >= model_.speed_min_mps))
        e.status = SignalStatus::kLowSpeed;
      else if (f.speed_mps < 0.9 * model_.speed_trained_lo_mps ||
               f.speed_mps > 1.1 * model_.speed_trained_hi_mps)
        e.status = SignalStatus::kSpeedOutOfRange;
    }
    if (hasClass(e.status)) {
      const auto d = model_.decide(e.band_power_db, f.speed_mps);
      if (d.road_class == RoadClass::kUnknown || !std::isfinite(d.confidence) ||
          !std::isfinite(d.water_mm) || !std::isfinite(d.water_probability)) {
        e.status = SignalStatus::kNonFinite;  // never a class with a NaN beside it
      } else {
        e.road_class = d.road_class, e.confidence = d.confidence, e.water_mm = d.water_mm;
        e.water_probability = d.water_probability;
      }
    }
    out.push_back(e);
  }
}

// --------------------------------------------------------------------------------------------

WetnessTrainer::WetnessTrainer(const Options& options) : options_(options) {
  options.analysis.validate();
  // The model file's ranges (fromYamlFile): a trainer never makes a model its reader refuses.
  if (!(options.speed_ref_mps >= 0.1 && options.speed_ref_mps <= 100))
    throw std::invalid_argument(
        "speed_ref_mps: expected a reference speed in [0.1, 100] m/s, got " +
        num(options.speed_ref_mps));
  if (!(options.speed_min_mps >= 0 && options.speed_min_mps <= 100))
    throw std::invalid_argument("speed_min_mps: expected [0, 100] m/s, got " +
                                num(options.speed_min_mps));
}

void WetnessTrainer::beginRun(double sample_rate, const std::string& label) {
  if (sample_rate_ != 0 && sample_rate != sample_rate_)
    throw std::invalid_argument("run '" + label + "': sample rate " + num(sample_rate) +
                                " Hz differs from the first run's " + num(sample_rate_) +
                                " Hz; train on one rate");
  if (sample_rate_ == 0) {
    sample_rate_ = sample_rate;
    const double top = std::min(options_.band_max_hz, sample_rate / 2);
    for (double lo = options_.band_min_hz; lo + options_.grid_hz <= top + 1e-9;
         lo += options_.grid_hz)
      grid_.push_back({lo, lo + options_.grid_hz});
    if (options_.fixed_lo_hz > 0 && options_.fixed_hi_hz > 0) {
      grid_.clear();
      grid_.push_back({options_.fixed_lo_hz, options_.fixed_hi_hz});
    }
    if (grid_.empty()) throw std::invalid_argument("no candidate band below fs/2");
  }
  analyzer_ = std::make_unique<WindowAnalyzer>(options_.analysis, sample_rate, grid_);
  labels_.push_back(label);
  samples_ = 0;
  last_water_ = -1;
  last_change_t_ = -1e300;
}

void WetnessTrainer::push(const double* x, std::size_t n, double speed_mps, double water_mm) {
  if (!analyzer_) throw std::logic_error("WetnessTrainer::push before beginRun");
  if (water_mm != last_water_) {
    if (last_water_ >= 0) last_change_t_ = static_cast<double>(samples_) / sample_rate_;
    last_water_ = water_mm;
  }
  samples_ += n;
  scratch_.clear();
  analyzer_->push(x, n, speed_mps, scratch_);
  const double w = analyzer_->windowSeconds();
  for (const WindowFeatures& f : scratch_) {
    // A window that began before the last change (or within settle_s after it) mixes two water
    // heights or holds the transient of the spray.
    if (f.t - w < last_change_t_ + options_.settle_s - 1e-9 || f.status != SignalStatus::kOk ||
        !(f.speed_mps >= options_.speed_min_mps && f.speed_mps <= kMaxSpeedMps)) {
      ++excluded_;
      continue;
    }
    Row r;
    r.speed_mps = static_cast<float>(f.speed_mps);
    r.water_mm = static_cast<float>(water_mm);
    r.grid_power_v2.assign(f.band_power_v2.begin(), f.band_power_v2.end());
    rows_.push_back(std::move(r));
  }
}

namespace {
struct LineFit {
  double a = 0, b = 0, sigma = 1;
  std::size_t n = 0;
};
/// Least squares y = a + b x (b = 0 if x does not vary); sigma = rms residual (>= 0.05 dB).
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = x.size();
  if (f.n == 0) return f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < f.n; ++i)
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double n = static_cast<double>(f.n), den = n * sxx - sx * sx;
  f.b = std::abs(den) > 1e-12 * n * n ? (n * sxy - sx * sy) / den : 0.0;
  f.a = (sy - f.b * sx) / n;
  double r2 = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double r = y[i] - f.a - f.b * x[i];
    r2 += r * r;
  }
  f.sigma = std::max(0.05, std::sqrt(r2 / std::max(1.0, n - 2)));
  return f;
}
}  // namespace

WetnessModel WetnessTrainer::fit(const std::string& mount) const {
  if (rows_.empty()) throw std::invalid_argument("no usable training windows");
  const std::size_t ng = grid_.size();
  std::vector<double> xs(rows_.size());
  std::vector<int> cls(rows_.size());
  double vlo = 1e300, vhi = -1e300;
  std::array<std::size_t, kRoadClasses> counts{};
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    xs[i] = std::log10(rows_[i].speed_mps / options_.speed_ref_mps);
    cls[i] = static_cast<int>(classOfWaterHeight(rows_[i].water_mm));
    ++counts[cls[i]];
    vlo = std::min<double>(vlo, rows_[i].speed_mps),
    vhi = std::max<double>(vhi, rows_[i].speed_mps);
  }
  constexpr std::size_t kMinWindows = 20;
  if (counts[0] < kMinWindows)
    throw std::invalid_argument("training needs at least 20 dry windows, got " +
                                std::to_string(counts[0]));
  int lowest_wet = -1;
  for (std::size_t c = 1; c < kRoadClasses; ++c)
    if (counts[c] >= kMinWindows) {
      lowest_wet = static_cast<int>(c);
      break;
    }
  if (lowest_wet < 0)
    throw std::invalid_argument("training needs at least 20 windows of a wet class");
  // cumulative band powers per row
  std::vector<double> cum(rows_.size() * (ng + 1), 0.0);
  for (std::size_t i = 0; i < rows_.size(); ++i)
    for (std::size_t g = 0; g < ng; ++g)
      cum[i * (ng + 1) + g + 1] = cum[i * (ng + 1) + g] + rows_[i].grid_power_v2[g];
  auto bandDb = [&](std::size_t i, std::size_t g0, std::size_t g1) {
    return 10 * std::log10(std::max(cum[i * (ng + 1) + g1] - cum[i * (ng + 1) + g0], 1e-300));
  };
  const double xlo = std::log10(vlo / options_.speed_ref_mps),
               xhi = std::log10(vhi / options_.speed_ref_mps);
  std::size_t best_g0 = 0, best_g1 = ng;
  double best_sep = -1e300;
  const bool fixed = options_.fixed_lo_hz > 0 && options_.fixed_hi_hz > 0;
  if (!fixed) {
    std::vector<double> xd, yd, xw, yw;
    for (std::size_t g0 = 0; g0 < ng; ++g0)
      for (std::size_t g1 = g0 + 2; g1 <= ng; ++g1) {  // at least two grid steps wide
        xd.clear(), yd.clear(), xw.clear(), yw.clear();
        for (std::size_t i = 0; i < rows_.size(); ++i) {
          if (cls[i] == 0) xd.push_back(xs[i]), yd.push_back(bandDb(i, g0, g1));
          if (cls[i] == lowest_wet) xw.push_back(xs[i]), yw.push_back(bandDb(i, g0, g1));
        }
        const LineFit d = fitLine(xd, yd), w = fitLine(xw, yw);
        double sep = 1e300;
        for (double x : {xlo, xhi})
          sep = std::min(sep, (w.a + w.b * x - d.a - d.b * x) / (d.sigma + w.sigma));
        if (sep > best_sep) best_sep = sep, best_g0 = g0, best_g1 = g1;
      }
  }
  WetnessModel m;
  m.mount = mount;
  m.analysis = options_.analysis;
  m.band_lo_hz = fixed ? options_.fixed_lo_hz : grid_[best_g0][0];
  m.band_hi_hz = fixed ? options_.fixed_hi_hz : grid_[best_g1 - 1][1];
  m.speed_ref_mps = options_.speed_ref_mps;
  m.speed_min_mps = options_.speed_min_mps;
  m.speed_trained_lo_mps = vlo, m.speed_trained_hi_mps = vhi;
  std::array<std::vector<double>, kRoadClasses> cx, cy;
  std::vector<std::array<double, 3>> hx;
  std::vector<double> hy;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const double p = bandDb(i, best_g0, best_g1);
    cx[cls[i]].push_back(xs[i]), cy[cls[i]].push_back(p);
    if (rows_[i].water_mm > 0) {
      hx.push_back({1.0, p, xs[i]});
      hy.push_back(std::log10(rows_[i].water_mm));
    }
  }
  for (std::size_t c = 0; c < kRoadClasses; ++c) {
    if (counts[c] < kMinWindows) continue;
    const LineFit f = fitLine(cx[c], cy[c]);
    m.classes[c] = {f.a, f.b, f.sigma, f.n};
  }
  // water height: least squares on [1, P_db, x] (normal equations, 3x3, Cramer-free solve)
  double a[3][4] = {};
  for (std::size_t i = 0; i < hx.size(); ++i)
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a[r][c] += hx[i][r] * hx[i][c];
      a[r][3] += hx[i][r] * hy[i];
    }
  for (int c = 0; c < 3; ++c) {  // Gaussian elimination with partial pivoting
    int piv = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    std::swap(a[c], a[piv]);
    if (std::abs(a[c][c]) < 1e-12) {
      a[c][c] = 1, a[c][3] = 0;  // degenerate (e.g. one speed): drop the regressor
      for (int k = 0; k < 3; ++k)
        if (k != c) a[c][k] = 0;
    }
    for (int r = 0; r < 3; ++r)
      if (r != c) {
        const double f = a[r][c] / a[c][c];
        for (int k = c; k < 4; ++k) a[r][k] -= f * a[c][k];
      }
  }
  for (int c = 0; c < 3; ++c) m.height_coeffs[c] = a[c][3] / a[c][c];
  std::ostringstream prov;
  prov << rows_.size() << " windows from " << labels_.size() << " runs (" << excluded_
       << " transient or flagged left out), speeds " << num(vlo * 3.6) << "-" << num(vhi * 3.6)
       << " km/h";
  if (!fixed)
    prov << ", band chosen on a " << num(options_.grid_hz) << " Hz grid, separation "
         << num(best_sep);
  m.provenance = prov.str();
  return m;
}

}  // namespace motomu::wetness
