/// @file signal_model.cpp
/// Sensor, powertrain and track files; the block-wise signal simulator.
#include "motomu/wetness/signal_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/data_dir.hpp"
#include "motomu/core/error.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu::wetness {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) {
    std::ostringstream s;
    s << field << ": expected " << expected << ", got " << got;
    throw std::invalid_argument(s.str());
  }
}
}  // namespace

const char* toString(Mount m) { return m == Mount::kFender ? "fender" : "engine_plate"; }

Mount mountFromString(const std::string& s) {
  if (s == "fender") return Mount::kFender;
  if (s == "engine" || s == "engine_plate") return Mount::kEnginePlate;
  throw std::invalid_argument("expected a mount 'fender' or 'engine' (engine_plate), got '" + s +
                              "'");
}

void SensorParameters::validate() const {
  const auto& m = membrane;
  require(m.resonance_hz > 10 && m.resonance_hz < 1e6, "membrane.resonance_hz",
          "a value in (10, 1e6) Hz", m.resonance_hz);
  require(m.damping_ratio > 0 && m.damping_ratio < 1, "membrane.damping_ratio", "a value in (0, 1)",
          m.damping_ratio);
  require(m.sensitivity_v_per_n > 0, "membrane.sensitivity_v_per_n", "> 0", m.sensitivity_v_per_n);
  require(m.effective_mass_kg > 0, "membrane.effective_mass_kg", "> 0", m.effective_mass_kg);
  require(m.electronic_noise_v >= 0, "membrane.electronic_noise_v", ">= 0", m.electronic_noise_v);
  require(spray.contact_width_m > 0, "spray.contact_width_m", "> 0", spray.contact_width_m);
  require(spray.droplet_diameter_m > 0, "spray.droplet_diameter_m", "> 0",
          spray.droplet_diameter_m);
  require(spray.droplet_log_spread >= 0, "spray.droplet_log_spread", ">= 0",
          spray.droplet_log_spread);
  require(spray.wetting_time_s > 0, "spray.wetting_time_s", "> 0", spray.wetting_time_s);
  require(spray.drying_revolutions > 0, "spray.drying_revolutions", "> 0",
          spray.drying_revolutions);
  for (const auto* mp : {&fender, &engine_plate}) {
    const std::string n = mp == &fender ? "fender." : "engine_plate.";
    require(mp->capture_fraction >= 0 && mp->capture_fraction <= 1, n + "capture_fraction",
            "a value in [0, 1]", mp->capture_fraction);
    require(mp->exposure_half_mm >= 0, n + "exposure_half_mm", ">= 0", mp->exposure_half_mm);
    require(mp->exposure_exponent > 0, n + "exposure_exponent", "> 0", mp->exposure_exponent);
    require(mp->engine_gain >= 0, n + "engine_gain", ">= 0", mp->engine_gain);
    require(mp->road_gain >= 0, n + "road_gain", ">= 0", mp->road_gain);
  }
  require(road.speed_ref_mps > 0, "road.speed_ref_mps", "> 0", road.speed_ref_mps);
  require(road.corner_hz > 0, "road.corner_hz", "> 0", road.corner_hz);
}

double Powertrain::engineRpm(double speed_mps, int gear) const {
  if (gear < 1 || gear > static_cast<int>(gear_ratios.size()))
    throw std::invalid_argument("gear " + std::to_string(gear) + ": expected 1.." +
                                std::to_string(gear_ratios.size()));
  return speed_mps / rear_wheel_radius_m * final_ratio * gear_ratios[gear - 1] * primary_ratio *
         60.0 / (2 * kPi);
}

void Powertrain::validate() const {
  require(primary_ratio > 0, "primary_ratio", "> 0", primary_ratio);
  require(final_ratio > 0, "final_ratio", "> 0", final_ratio);
  require(!gear_ratios.empty(), "gear_ratios", "at least one gear", 0);
  for (double g : gear_ratios) require(g > 0, "gear_ratios", "ratios > 0", g);
  require(rear_wheel_radius_m > 0, "rear_wheel_radius_m", "> 0", rear_wheel_radius_m);
  require(engine.cylinders >= 1 && engine.cylinders <= 16, "engine.cylinders", "1..16",
          engine.cylinders);
  require(engine.idle_rpm > 0 && engine.max_rpm > engine.idle_rpm, "engine.max_rpm",
          "> idle_rpm > 0", engine.max_rpm);
  require(engine.rpm_ref > 0, "engine.rpm_ref", "> 0", engine.rpm_ref);
  require(engine.broadband_corner_hz > 0, "engine.broadband_corner_hz", "> 0",
          engine.broadband_corner_hz);
}

double Track::duration() const {
  double d = 0;
  for (const auto& s : segments) d += s.duration_s;
  return d;
}

Track::State Track::stateAt(double t) const {
  double t0 = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    if (t < t0 + s.duration_s || i + 1 == segments.size()) {
      const double u = std::clamp((t - t0) / s.duration_s, 0.0, 1.0);
      return {s.water_mm, s.speed_start_mps + u * (s.speed_end_mps - s.speed_start_mps), s.gear, i};
    }
    t0 += s.duration_s;
  }
  return {0, 0, 0, 0};
}

std::vector<double> Track::transitions() const {
  std::vector<double> out;
  double t0 = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (i > 0 && segments[i].water_mm != segments[i - 1].water_mm) out.push_back(t0);
    t0 += segments[i].duration_s;
  }
  return out;
}

void Track::validate(const Powertrain& p) const {
  if (segments.empty()) throw std::invalid_argument("segments: expected at least one segment");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    const std::string k = "segments[" + std::to_string(i) + "]";
    require(s.duration_s > 0, k + ".duration_s", "> 0", s.duration_s);
    require(s.water_mm >= 0 && s.water_mm <= 50, k + ".water_mm", "a value in [0, 50] mm",
            s.water_mm);
    for (double v : {s.speed_start_mps, s.speed_end_mps})
      require(v >= 0 && v <= 100, k + ".speed_kmh", "a value in [0, 360] km/h", v * 3.6);
    require(s.gear >= 1 && s.gear <= static_cast<int>(p.gear_ratios.size()), k + ".gear",
            "a gear 1.." + std::to_string(p.gear_ratios.size()), s.gear);
    for (double v : {s.speed_start_mps, s.speed_end_mps}) {
      const double rpm = p.engineRpm(v, s.gear);
      if (v > 1.0 && rpm > p.engine.max_rpm)
        require(false, k + ".gear",
                "an engine speed <= max_rpm " + std::to_string(p.engine.max_rpm) + " (speed " +
                    std::to_string(v * 3.6) + " km/h) in rpm",
                rpm);
    }
  }
  require(sample_rate_hz >= 1000 && sample_rate_hz <= 1e6, "sample_rate_hz",
          "a value in [1000, 1e6] Hz", sample_rate_hz);
  require(truth_rate_hz > 0 && truth_rate_hz <= sample_rate_hz, "truth_rate_hz",
          "a value in (0, sample_rate_hz]", truth_rate_hz);
}

std::string shippedDataDir() { return dataDir(); }

namespace {
template <class Fn>
void wrapValidation(const std::string& path, Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const size_t colon = what.find(':');
    throw InputError(path, 0, colon == std::string::npos ? "" : what.substr(0, colon),
                     colon == std::string::npos ? what : what.substr(colon + 2));
  }
}

void readMount(const ConfigMap& m, MountParameters& p) {
  p.capture_fraction = m.number("capture_fraction", p.capture_fraction, 0, 1);
  p.exposure_half_mm = m.number("exposure_half_mm", p.exposure_half_mm, 0, 100);
  p.exposure_exponent = m.number("exposure_exponent", p.exposure_exponent, 0.1, 10);
  p.engine_gain = m.number("engine_gain", p.engine_gain, 0, 1e3);
  p.road_gain = m.number("road_gain", p.road_gain, 0, 1e3);
  m.finish();
}
}  // namespace

SensorParameters loadSensorParameters(const std::string& path) {
  const ConfigMap map(loadYamlFile(path), path);
  SensorParameters s;
  map.allow("name");
  {
    const ConfigMap m = map.map("membrane");
    auto& p = s.membrane;
    p.resonance_hz = m.number("resonance_hz", p.resonance_hz, 10, 1e6);
    p.damping_ratio = m.number("damping_ratio", p.damping_ratio, 1e-4, 0.999);
    p.sensitivity_v_per_n = m.number("sensitivity_v_per_n", p.sensitivity_v_per_n, 1e-9, 1e6);
    p.effective_mass_kg = m.number("effective_mass_kg", p.effective_mass_kg, 1e-9, 10);
    p.electronic_noise_v = m.number("electronic_noise_v", p.electronic_noise_v, 0, 10);
    m.finish();
  }
  {
    const ConfigMap m = map.map("spray");
    auto& p = s.spray;
    p.contact_width_m = m.number("contact_width_m", p.contact_width_m, 1e-3, 1);
    p.droplet_diameter_m = m.number("droplet_diameter_m", p.droplet_diameter_m, 1e-6, 0.01);
    p.droplet_log_spread = m.number("droplet_log_spread", p.droplet_log_spread, 0, 3);
    p.impact_speed_ratio = m.number("impact_speed_ratio", p.impact_speed_ratio, 0, 2);
    p.wetting_time_s = m.number("wetting_time_s", p.wetting_time_s, 1e-5, 10);
    p.drying_revolutions = m.number("drying_revolutions", p.drying_revolutions, 1e-3, 1e3);
    p.tread_capacity_mm = m.number("tread_capacity_mm", p.tread_capacity_mm, 0, 50);
    p.water_density_kg_m3 = m.number("water_density_kg_m3", p.water_density_kg_m3, 900, 1100);
    m.finish();
  }
  readMount(map.map("fender"), s.fender);
  readMount(map.map("engine_plate"), s.engine_plate);
  {
    const ConfigMap m = map.map("road");
    auto& p = s.road;
    p.rms_m_s2 = m.number("rms_m_s2", p.rms_m_s2, 0, 1e4);
    p.speed_ref_mps = m.number("speed_ref_mps", p.speed_ref_mps, 0.1, 100);
    p.speed_exponent = m.number("speed_exponent", p.speed_exponent, 0, 5);
    p.corner_hz = m.number("corner_hz", p.corner_hz, 1, 1e5);
    m.finish();
  }
  {
    const ConfigMap m = map.map("variation");
    auto& p = s.variation;
    p.road_level_db = m.number("road_level_db", p.road_level_db, 0, 20);
    p.engine_level_db = m.number("engine_level_db", p.engine_level_db, 0, 20);
    p.droplet_size_rel = m.number("droplet_size_rel", p.droplet_size_rel, 0, 1);
    p.sensitivity_db = m.number("sensitivity_db", p.sensitivity_db, 0, 20);
    m.finish();
  }
  map.finish();
  wrapValidation(path, [&] { s.validate(); });
  return s;
}

Powertrain loadPowertrain(const std::string& path) {
  const ConfigMap map(loadYamlFile(path), path);
  Powertrain p;
  p.name = map.string("name", "");
  const std::string bike = map.path("bike", "");
  if (!bike.empty()) {
    try {
      p.rear_wheel_radius_m = BikeParameters::fromYamlFile(bike).radius_rear;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      map.fail("bike", e.what());
    }
  }
  if (map.has("rear_wheel_radius_m")) {
    if (!bike.empty()) map.fail("rear_wheel_radius_m", "give either 'bike' or this, not both");
    p.rear_wheel_radius_m = map.number("rear_wheel_radius_m", 0.3, 0.05, 1.0);
  }
  p.primary_ratio = map.requiredNumber("primary_ratio", 0.1, 10);
  p.final_ratio = map.requiredNumber("final_ratio", 0.1, 20);
  p.gear_ratios = map.numberList("gear_ratios");
  for (std::size_t i = 0; i < p.gear_ratios.size(); ++i)
    if (!(p.gear_ratios[i] > 0.1 && p.gear_ratios[i] < 10))
      map.fail("gear_ratios", "expected ratios in (0.1, 10), got " +
                                  std::to_string(p.gear_ratios[i]) + " at index " +
                                  std::to_string(i));
  {
    const ConfigMap m = map.map("engine");
    auto& e = p.engine;
    e.cylinders = m.integer("cylinders", e.cylinders, 1, 16);
    e.idle_rpm = m.number("idle_rpm", e.idle_rpm, 100, 5000);
    e.max_rpm = m.number("max_rpm", e.max_rpm, 1000, 30000);
    e.rpm_ref = m.number("rpm_ref", e.rpm_ref, 100, 30000);
    e.rpm_exponent = m.number("rpm_exponent", e.rpm_exponent, 0, 5);
    e.firing_order_amplitude = m.number("firing_order_amplitude", e.firing_order_amplitude, 0, 1e4);
    e.other_order_amplitude = m.number("other_order_amplitude", e.other_order_amplitude, 0, 1e4);
    e.half_orders = m.integer("half_orders", e.half_orders, 0, 200);
    e.broadband_rms = m.number("broadband_rms", e.broadband_rms, 0, 1e4);
    e.broadband_corner_hz = m.number("broadband_corner_hz", e.broadband_corner_hz, 1, 1e5);
    m.finish();
  }
  map.finish();
  wrapValidation(path, [&] { p.validate(); });
  return p;
}

TrackFile loadTrackFile(const std::string& path) {
  const ConfigMap map(loadYamlFile(path), path);
  TrackFile f;
  f.track.name = map.string("name", std::filesystem::path(path).stem().string());
  const std::string data = shippedDataDir() + "/data/wetness/";
  f.sensor_path = map.path("sensor", data + "sensor.yaml");
  f.powertrain_path = map.path("powertrain", data + "sport_tourer_powertrain.yaml");
  f.track.sample_rate_hz = map.number("sample_rate_hz", 50000.0, 1000, 1e6);
  f.track.truth_rate_hz = map.number("truth_rate_hz", 40.0, 0.1, 1e5);
  const YAML::Node segs = map.node("segments");
  if (!segs.IsDefined() || !segs.IsSequence() || segs.size() == 0)
    map.fail("segments",
             "expected a list of segments ({duration_s or length_m, water_mm, "
             "speed_kmh, gear})");
  double speed = -1, total_s = 0;
  int gear = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string key = "segments[" + std::to_string(i) + "]";
    if (!segs[i].IsMap()) ConfigMap::failAt(segs[i], path, key, "expected a mapping");
    const ConfigMap m(segs[i], path, key);
    TrackSegment s;
    s.water_mm = m.requiredNumber("water_mm", 0, 50);
    double v0 = speed, v1 = speed;
    if (m.has("speed_kmh")) {
      const YAML::Node n = m.node("speed_kmh");
      if (n.IsSequence()) {
        const std::vector<double> r = m.numberList("speed_kmh");
        if (r.size() != 2) m.fail("speed_kmh", "expected a speed or a ramp [from, to] in km/h");
        v0 = r[0] / 3.6, v1 = r[1] / 3.6;
      } else {
        v0 = v1 = m.number("speed_kmh", 0, 0, 360) / 3.6;
      }
    } else if (speed < 0) {
      m.fail("speed_kmh", "the first segment needs a speed (km/h); later ones carry it over");
    }
    if (v0 < 0 || v0 > 100 || v1 < 0 || v1 > 100)
      m.fail("speed_kmh", "expected speeds in [0, 360] km/h");
    gear = m.integer("gear", gear, 0, 20);
    if (gear == 0) m.fail("gear", "the first segment needs a gear; later ones carry it over");
    const bool has_d = m.has("duration_s"), has_l = m.has("length_m");
    if (has_d == has_l) m.fail("duration_s", "expected exactly one of duration_s or length_m");
    if (has_d) {
      s.duration_s = m.requiredNumber("duration_s", 1e-3, 1e6);
    } else {
      const double len = m.requiredNumber("length_m", 1e-3, 1e7);
      if (v0 + v1 <= 0) m.fail("length_m", "a segment by length needs a speed > 0");
      s.duration_s = 2 * len / (v0 + v1);
    }
    s.speed_start_mps = v0, s.speed_end_mps = v1, s.gear = gear;
    speed = v1;
    // The size is known before a sample is simulated: refuse what no WAV can hold.
    total_s += s.duration_s;
    if (total_s * f.track.sample_rate_hz > kMaxTrackSamples) {
      std::ostringstream msg;
      msg << "the track reaches " << total_s << " s at this segment, "
          << total_s * f.track.sample_rate_hz << " samples at " << f.track.sample_rate_hz
          << " Hz: expected at most " << kMaxTrackSamples << " samples";
      m.fail(has_d ? "duration_s" : "length_m", msg.str());
    }
    m.finish();
    f.track.segments.push_back(s);
  }
  map.finish();
  f.sensor = loadSensorParameters(f.sensor_path);
  f.powertrain = loadPowertrain(f.powertrain_path);
  wrapValidation(path, [&] { f.track.validate(f.powertrain); });
  return f;
}

// --------------------------------------------------------------------------------------------
// Simulator

namespace {
/// Second-order low-pass with unit DC gain (bilinear transform, Q = 1/sqrt(2)), for shaping
/// white noise.
struct LowPass2 {
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
  void design(double fc, double fs) {
    const double k = std::tan(kPi * std::min(fc, 0.45 * fs) / fs), q = std::sqrt(0.5);
    const double norm = 1 / (1 + k / q + k * k);
    b0 = k * k * norm, b1 = 2 * b0, b2 = b0;
    a1 = 2 * (k * k - 1) * norm, a2 = (1 - k / q + k * k) * norm;
  }
  /// Noise-equivalent bandwidth of the filtered white noise relative to fs/2 (for scaling the
  /// input so that the output has the requested rms), computed from the impulse response.
  double powerGain() const {
    LowPass2 c = *this;
    c.z1 = c.z2 = 0;
    double s = 0;
    for (int i = 0; i < 200000; ++i) {
      const double y = c.step(i == 0 ? 1.0 : 0.0);
      s += y * y;
      if (i > 1000 && std::abs(y) < 1e-12) break;
    }
    return s;
  }
  double step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
};
}  // namespace

struct SignalSimulator::Impl {
  Track track;
  SensorParameters sensor;
  Powertrain power;
  MountParameters mount;
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  double fs, dt;
  std::size_t total, done = 0;
  // membrane resonator, exact in continuous time: state (u, du/dt) propagated by Phi over a
  // sample; an impulse I at time t_i adds I (h(tau), h'(tau)), tau = time to the next sample
  double phi[4];
  double w0, wd, sigma, h_gain;  // h(t) = h_gain e^{-sigma t} sin(wd t)
  double u = 0, ud = 0;
  double h_half, hd_half;  // h and h' at T/2 (the vibration force, one impulse mid-sample)
  LowPass2 engine_lp, road_lp;
  double engine_lp_scale, road_lp_scale;
  double crank_phase = 0;
  std::vector<double> order_amp, order_phase;
  double tread_mm = 0;
  // run variation factors
  double road_factor, engine_factor, droplet_factor, sens_factor;
  std::size_t segment = 0;
  double segment_t0 = 0;
};

SignalSimulator::SignalSimulator(const Track& track, const SensorParameters& sensor,
                                 const Powertrain& powertrain, Mount mount, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  sensor.validate();
  powertrain.validate();
  track.validate(powertrain);
  Impl& s = *impl_;
  s.track = track, s.sensor = sensor, s.power = powertrain, s.mount = sensor.mount(mount);
  s.rng.seed(seed * 0x9E3779B97F4A7C15ULL + (mount == Mount::kFender ? 1 : 2));
  s.fs = track.sample_rate_hz, s.dt = 1.0 / s.fs;
  s.total = static_cast<std::size_t>(std::llround(track.duration() * s.fs));
  const auto& m = sensor.membrane;
  const double w0 = 2 * kPi * m.resonance_hz, z = m.damping_ratio;
  // h(t) = S w0^2 / wd e^{-z w0 t} sin(wd t): voltage per unit impulse, V/(N s)
  s.w0 = w0, s.wd = w0 * std::sqrt(1 - z * z), s.sigma = z * w0;
  s.h_gain = m.sensitivity_v_per_n * w0 * w0 / s.wd;
  const double ed = std::exp(-s.sigma * s.dt), c = std::cos(s.wd * s.dt),
               sn = std::sin(s.wd * s.dt);
  s.phi[0] = ed * (c + s.sigma / s.wd * sn), s.phi[1] = ed * sn / s.wd;
  s.phi[2] = -ed * w0 * w0 / s.wd * sn, s.phi[3] = ed * (c - s.sigma / s.wd * sn);
  s.h_half = s.h_gain * std::exp(-s.sigma * s.dt / 2) * std::sin(s.wd * s.dt / 2);
  s.hd_half = s.h_gain * std::exp(-s.sigma * s.dt / 2) *
              (s.wd * std::cos(s.wd * s.dt / 2) - s.sigma * std::sin(s.wd * s.dt / 2));
  s.engine_lp.design(powertrain.engine.broadband_corner_hz, s.fs);
  s.road_lp.design(sensor.road.corner_hz, s.fs);
  s.engine_lp_scale = 1 / std::sqrt(s.engine_lp.powerGain());
  s.road_lp_scale = 1 / std::sqrt(s.road_lp.powerGain());
  const auto& e = powertrain.engine;
  const int firing = std::max(1, e.cylinders);  // firing half-order index: cylinders/2 orders
  std::uniform_real_distribution<double> phase(0, 2 * kPi);
  for (int k = 1; k <= e.half_orders; ++k) {
    const bool is_firing = k % firing == 0;
    const double a = is_firing ? e.firing_order_amplitude / (k / firing)
                               : e.other_order_amplitude / std::ceil(k / 2.0);
    s.order_amp.push_back(a);
    s.order_phase.push_back(phase(s.rng));
  }
  const auto& v = sensor.variation;
  auto db = [&](double sd) { return std::pow(10.0, sd * s.normal(s.rng) / 20.0); };
  s.road_factor = db(v.road_level_db);
  s.engine_factor = db(v.engine_level_db);
  s.droplet_factor = std::exp(v.droplet_size_rel * s.normal(s.rng));
  s.sens_factor = db(v.sensitivity_db);
}

SignalSimulator::~SignalSimulator() = default;
SignalSimulator::SignalSimulator(SignalSimulator&&) noexcept = default;
SignalSimulator& SignalSimulator::operator=(SignalSimulator&&) noexcept = default;
double SignalSimulator::sampleRate() const { return impl_->fs; }
std::size_t SignalSimulator::totalSamples() const { return impl_->total; }
std::size_t SignalSimulator::samplesDone() const { return impl_->done; }
double SignalSimulator::treadWaterMm() const { return impl_->tread_mm; }

std::size_t SignalSimulator::generate(double* out, std::size_t n) {
  Impl& s = *impl_;
  const std::size_t count = std::min(n, s.total - s.done);
  const auto& sp = s.sensor.spray;
  const auto& mem = s.sensor.membrane;
  const auto& eng = s.power.engine;
  const double d_med = sp.droplet_diameter_m * s.droplet_factor;
  // Mean droplet volume of the log-normal diameter: E[d^3] = d_med^3 exp(9 s^2 / 2).
  const double vol_mean = kPi / 6 * d_med * d_med * d_med *
                          std::exp(4.5 * sp.droplet_log_spread * sp.droplet_log_spread);
  const double log_d_med = std::log(d_med);
  const double firing_div = 2.0;  // half-orders: k/2 per crank revolution
  for (std::size_t i = 0; i < count; ++i) {
    const double t = (s.done + i) * s.dt;
    while (s.segment + 1 < s.track.segments.size() &&
           t >= s.segment_t0 + s.track.segments[s.segment].duration_s) {
      s.segment_t0 += s.track.segments[s.segment].duration_s;
      ++s.segment;
    }
    const TrackSegment& seg = s.track.segments[s.segment];
    const double u = std::clamp((t - s.segment_t0) / seg.duration_s, 0.0, 1.0);
    const Track::State st{seg.water_mm,
                          seg.speed_start_mps + u * (seg.speed_end_mps - seg.speed_start_mps),
                          seg.gear, s.segment};
    const double v = st.speed_mps;
    // tread water film: first-order lag, fast up, slow down (revolutions of the front wheel)
    const double tau =
        st.water_mm > s.tread_mm
            ? sp.wetting_time_s
            : sp.drying_revolutions * 2 * kPi * s.power.rear_wheel_radius_m / std::max(v, 0.5);
    if (st.water_mm < s.tread_mm)
      s.tread_mm = std::min(s.tread_mm, std::max(st.water_mm, sp.tread_capacity_mm));
    s.tread_mm += (st.water_mm - s.tread_mm) * (1 - std::exp(-s.dt / tau));
    if (s.tread_mm < 1e-6 && st.water_mm == 0) s.tread_mm = 0;
    // propagate the membrane over this sample, then add what arrived during it
    {
      const double u0 = s.u, ud0 = s.ud;
      s.u = s.phi[0] * u0 + s.phi[1] * ud0;
      s.ud = s.phi[2] * u0 + s.phi[3] * ud0;
    }
    // droplet impacts on the sensor in this sample, at uniformly random times within it
    if (s.tread_mm > 0 && v > 0) {
      const double h = s.tread_mm;
      double eta = 1;
      if (s.mount.exposure_half_mm > 0) {
        const double a = std::pow(h, s.mount.exposure_exponent);
        eta = a / (a + std::pow(s.mount.exposure_half_mm, s.mount.exposure_exponent));
      }
      const double flux = sp.contact_width_m * v * h * 1e-3;  // m^3/s
      const double rate = s.mount.capture_fraction * eta * flux / vol_mean;
      std::poisson_distribution<int> drops(rate * s.dt);
      const int nd = drops(s.rng);
      const double vimp = sp.impact_speed_ratio * v;
      for (int k = 0; k < nd; ++k) {
        const double d = std::exp(log_d_med + sp.droplet_log_spread * s.normal(s.rng));
        const double impulse = sp.water_density_kg_m3 * kPi / 6 * d * d * d * vimp;
        const double tau = s.dt * s.uniform(s.rng);
        const double env = impulse * s.h_gain * std::exp(-s.sigma * tau);
        const double sw = std::sin(s.wd * tau), cw = std::cos(s.wd * tau);
        s.u += env * sw;
        s.ud += env * (s.wd * cw - s.sigma * sw);
      }
    }
    // engine vibration at the mount (m/s^2)
    double accel = 0;
    if (v > 0.1) {
      const double rpm = s.power.engineRpm(v, st.gear);
      const double level =
          s.mount.engine_gain * s.engine_factor * std::pow(rpm / eng.rpm_ref, eng.rpm_exponent);
      const double f_crank = rpm / 60.0;
      s.crank_phase += 2 * kPi * f_crank * s.dt;
      if (s.crank_phase > 2 * kPi * 1e6) s.crank_phase = std::fmod(s.crank_phase, 4 * kPi);
      double tonal = 0;
      for (std::size_t k = 0; k < s.order_amp.size(); ++k) {
        const double order = (k + 1) / firing_div;
        if (order * f_crank >= 0.45 * s.fs) break;
        tonal += s.order_amp[k] * std::sin(order * s.crank_phase + s.order_phase[k]);
      }
      accel += level *
               (tonal + eng.broadband_rms * s.engine_lp_scale * s.engine_lp.step(s.normal(s.rng)));
      // road vibration
      const auto& rd = s.sensor.road;
      accel += s.mount.road_gain * s.road_factor * rd.rms_m_s2 *
               std::pow(v / rd.speed_ref_mps, rd.speed_exponent) * s.road_lp_scale *
               s.road_lp.step(s.normal(s.rng));
    }
    // base excitation: force m_eff a over the sample, as one impulse at its middle
    const double j = mem.effective_mass_kg * accel * s.dt;
    s.u += j * s.h_half, s.ud += j * s.hd_half;
    out[i] = s.sens_factor * s.u + mem.electronic_noise_v * s.normal(s.rng);
  }
  s.done += count;
  return count;
}

}  // namespace motomu::wetness
