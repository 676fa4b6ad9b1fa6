#pragma once
/// @file classifier.hpp
/// Road-wetness classification from the band power of the sensor signal, per analysis window,
/// streamed: feed blocks of samples (and the vehicle speed), receive one result per hop.
///
/// Band power of a window (M segments, Welch as in spectrum.hpp):
///   P = mean_j sum_{f_lo <= f_k < f_hi} P_j(f_k) fs/N   (V^2),  band_power_db = 10 log10(P).
/// Per class c a speed law  mu_c(v) = a_c + b_c log10(v / v_ref)  with spread sigma_c (dB);
/// posterior p(c | P, v) ~ N(P_db; mu_c(v), sigma_c) (equal priors); class = argmax,
/// confidence = its posterior. Water height (not dry):
///   log10(h / 1 mm) = g0 + g1 (P_db - 10 log10 1 V^2) + g2 log10(v / v_ref), clamped to the class.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motomu/wetness/spectrum.hpp"

namespace motomu::wetness {

enum class RoadClass { kDry, kDamp, kWet, kPonding, kUnknown };
constexpr std::size_t kRoadClasses = 4;  ///< dry..ponding (kUnknown is not a class)
const char* toString(RoadClass c);
/// @throws std::invalid_argument for an unknown name.
RoadClass roadClassFromString(const std::string& s);
/// Class boundaries in water height (mm): dry < 0.01 <= damp < 0.2 <= wet < 1.0 <= ponding.
RoadClass classOfWaterHeight(double water_mm);
double classLowerMm(RoadClass c);
double classUpperMm(RoadClass c);

/// Why a window has no class (or a class to be read with care).
enum class SignalStatus {
  kOk,
  kNonFinite,  ///< a NaN/Inf sample (or one beyond +-kMaxSampleV) in the window, or a band power
               ///< or class posterior outside floating-point range: no class
  kConstant,   ///< peak-to-peak below the constant tolerance: no class
  kClipped,    ///< samples stuck at the window's extreme: no class
  kLowSpeed,   ///< below the model's minimum speed (little or no spray): no class
  kSpeedOutOfRange,  ///< outside the trained speed range by more than 10 %: classified, flagged
  /// the speed is unknown (not covered by the speed log), non-finite, negative or above
  /// kMaxSpeedMps: no class
  kBadSpeed
};

/// Highest plausible vehicle speed, m/s (540 km/h); a window's speed above it has no class.
constexpr double kMaxSpeedMps = 150.0;
const char* toString(SignalStatus s);
/// True for the statuses that give a class.
bool hasClass(SignalStatus s);

/// Analysis window: segments (spectrum.hpp) grouped into windows of `window_s`, one every `hop_s`.
struct AnalysisOptions {
  double segment_s = 0.01;  ///< segment length (500 samples at 50 kHz; rounded at other rates)
  double overlap = 0.5;
  WindowType window = WindowType::kHann;
  double window_s = 0.1;               ///< analysis window length, s
  double hop_s = 0.025;                ///< time between results, s
  double constant_tolerance_v = 1e-9;  ///< peak-to-peak below this: a constant signal
  double clip_fraction = 0.01;         ///< share of samples at the extreme that means clipped
  /// Full scale of an integer recording, V (0 = unknown): samples at +-full scale are clipped.
  double full_scale_v = 0;
  /// Segment options at a sample rate (N = round(segment_s fs), at least 8).
  SegmentOptions segmentOptions(double sample_rate) const;
  /// @throws std::invalid_argument for a non-positive length or hop > window.
  void validate() const;
};

/// One analysis window's features: the power in each requested band.
struct WindowFeatures {
  double t = 0;          ///< time of the window's last sample + 1/fs, s
  double speed_mps = 0;  ///< mean vehicle speed over the window
  SignalStatus status = SignalStatus::kOk;
  std::vector<double> band_power_v2;  ///< per band, V^2
};

/// Streams samples into per-window band powers (several bands at once; used by training and by
/// the classifier). Memory: one segment plus a ring of window-many segment band powers.
class WindowAnalyzer {
 public:
  /// `bands` in Hz, each [lo, hi) with 0 <= lo < hi <= fs/2.
  /// @throws std::invalid_argument for a band outside 0..fs/2 or bad options.
  WindowAnalyzer(const AnalysisOptions& options, double sample_rate,
                 std::vector<std::array<double, 2>> bands);
  ~WindowAnalyzer();
  WindowAnalyzer(const WindowAnalyzer&) = delete;
  WindowAnalyzer& operator=(const WindowAnalyzer&) = delete;
  /// Appends the windows completed by these samples (speed applies to all of them, m/s).
  void push(const double* x, std::size_t n, double speed_mps, std::vector<WindowFeatures>& out);
  std::size_t segmentsPerWindow() const;
  std::size_t segmentsPerHop() const;
  double windowSeconds() const;  ///< actual window length after rounding to segments

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The trained classifier (data/wetness/*.yaml).
struct WetnessModel {
  struct ClassLaw {
    double intercept_db = 0;  ///< a_c: mean band power at v_ref, dB re 1 V^2
    double slope_db = 0;      ///< b_c: dB per decade of speed
    double sigma_db = 1;      ///< spread of the window band power, dB
    std::size_t windows = 0;  ///< training windows of the class (0 = class not trained)
  };
  std::string mount;  ///< the mount of the training runs (information only)
  AnalysisOptions analysis;
  double band_lo_hz = 3000, band_hi_hz = 12000;
  double speed_ref_mps = 22.22;
  double speed_min_mps = 8.0;  ///< below: kLowSpeed
  double speed_trained_lo_mps = 0, speed_trained_hi_mps = 0;
  std::array<ClassLaw, kRoadClasses> classes;
  std::array<double, 3> height_coeffs{0, 0, 0};  ///< g0, g1, g2
  std::string provenance;                        ///< what it was trained on (information only)

  /// Class laws, posteriors and the water height at band power P_db and speed v.
  struct Decision {
    RoadClass road_class;
    double confidence;         ///< posterior of road_class
    double water_mm;           ///< water height estimate (0 when dry)
    double water_probability;  ///< 1 - posterior of dry
  };
  Decision decide(double band_power_db, double speed_mps) const;
  /// @throws InputError naming the file/key for a bad model file.
  static WetnessModel fromYamlFile(const std::string& path);
  /// The same reader on YAML text; `name` stands for the file in messages.
  static WetnessModel fromYamlText(const std::string& text, const std::string& name);
  /// Writes the model; the text is read back through fromYamlText first, so a model the reader
  /// would refuse (a NaN coefficient, a value out of range) is never written.
  /// @throws InputError (key `--out`) naming what the reader refused, or a failed write.
  void writeYamlFile(const std::string& path) const;
};

/// One result per hop.
struct WetnessEstimate {
  double t = 0;              ///< s (end of the window)
  double band_power_db = 0;  ///< dB re 1 V^2 (NaN only for kNonFinite)
  RoadClass road_class = RoadClass::kUnknown;
  double water_mm = 0;    ///< estimated water height (0 when dry or no class)
  double confidence = 0;  ///< posterior of the class, 0 when no class
  /// posterior of water of any class (damp, wet or ponding) = 1 - posterior of dry, 0 when no
  /// class
  double water_probability = 0;
  double speed_mps = 0;
  SignalStatus status = SignalStatus::kOk;
};

/// Streaming classifier for one sensor: push blocks of samples with the current speed.
class StreamingClassifier {
 public:
  /// @throws std::invalid_argument if fs/2 < the model's band_hi (rate too low for the band).
  StreamingClassifier(const WetnessModel& model, double sample_rate);
  /// Appends one estimate per completed window (preallocate `out` to avoid reallocation).
  void push(const double* x, std::size_t n, double speed_mps, std::vector<WetnessEstimate>& out);
  const WetnessModel& model() const { return model_; }
  double windowSeconds() const { return analyzer_.windowSeconds(); }

 private:
  WetnessModel model_;
  WindowAnalyzer analyzer_;
  std::vector<WindowFeatures> features_;
};

/// Collects labelled windows and fits a WetnessModel; the band is chosen from a grid of
/// candidate edges to maximise the separation of dry from the lowest wet class over speed.
class WetnessTrainer {
 public:
  struct Options {
    AnalysisOptions analysis;
    double grid_hz = 500.0;                   ///< spacing of the candidate band edges
    double band_min_hz = 500.0;               ///< lowest candidate lower edge
    double band_max_hz = 20000.0;             ///< highest candidate upper edge (also <= fs/2)
    double fixed_lo_hz = 0, fixed_hi_hz = 0;  ///< both > 0: use this band, no search
    double speed_ref_mps = 22.22;
    double speed_min_mps = 8.0;
    /// Windows starting less than this after a water change are transients, not class examples.
    double settle_s = 1.0;
  };
  explicit WetnessTrainer(const Options& options);
  /// Starts a run at its sample rate (all runs must share the rate's candidate grid up to fs/2).
  void beginRun(double sample_rate, const std::string& label);
  /// Samples with their labels: the road's water height and speed for the whole block.
  void push(const double* x, std::size_t n, double speed_mps, double water_mm);
  /// Windows whose water height changed inside them are not used.
  WetnessModel fit(const std::string& mount) const;
  std::size_t windows() const { return rows_.size(); }

 private:
  struct Row {
    float speed_mps;
    float water_mm;
    std::vector<float> grid_power_v2;  ///< power per candidate grid band, V^2
  };
  Options options_;
  double sample_rate_ = 0;
  std::vector<std::array<double, 2>> grid_;
  std::unique_ptr<WindowAnalyzer> analyzer_;
  std::vector<WindowFeatures> scratch_;
  std::vector<Row> rows_;
  std::vector<std::string> labels_;
  std::size_t samples_ = 0;
  double last_water_ = -1;
  double last_change_t_ = 0;
  std::size_t excluded_ = 0;
};

}  // namespace motomu::wetness
