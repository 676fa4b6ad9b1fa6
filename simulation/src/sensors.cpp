/// @file sensors.cpp
#include "motomu/simulation/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"

namespace motomu {

namespace {
void check(double v, double lo, double hi, const std::string& field, const std::string& unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream msg;
    msg << "sensors." << field << ": expected a value in [" << lo << ", " << hi << "] " << unit
        << ", got " << v;
    throw std::invalid_argument(msg.str());
  }
}

// Ranges shared by validate() and fromConfig().
constexpr double kMaxRate = 1e6;          // Hz
constexpr double kMaxAxNoise = 100.0;     // m/s^2
constexpr double kMaxOmegaNoise = 100.0;  // rad/s
constexpr double kMaxTorqueNoise = 1e4;   // N m
constexpr int kMinTeeth = 4, kMaxTeeth = 1000;
constexpr double kMaxLatency = 1.0;            // s
constexpr double kMaxMinSpeed = 100.0;         // rad/s
constexpr double kMaxPitchError = 0.2;         // fraction of a pitch (edges stay in order)
constexpr double kMaxJitter = 1e-3;            // s
constexpr double kMaxTimerResolution = 1e-3;   // s
constexpr double kMaxSignalResolution = 10.0;  // rad/s
constexpr double kMaxScaleError = 0.5;         // relative
constexpr double kMaxPitchDeg = 30.0;          // deg, mounting pitch
constexpr double kMaxEngineRatio = 50.0;
constexpr double kMaxOrder = 24.0;
constexpr double kMaxVibration = 50.0;  // m/s^2
constexpr double kMinGain = 0.1, kMaxGain = 5.0;
constexpr double kMaxLag = 2.0;  // s
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Samples per CAN frame, 0 if the CAN rate does not divide the sensor rate (to 1e-6).
int framesEvery(double sensor_rate, double can_rate) {
  const double ratio = sensor_rate / can_rate;
  const double n = std::round(ratio);
  if (n < 1 || std::abs(ratio - n) > 1e-6 * n) return 0;
  return static_cast<int>(n);
}

void validateToneRing(const ToneRingOptions& o, double sensor_rate, const std::string& wheel) {
  if (!o.enabled()) {
    if (o.teeth < 0) {
      throw std::invalid_argument("sensors.wheel_speed." + wheel + ".teeth: expected >= 0, got " +
                                  std::to_string(o.teeth));
    }
    return;
  }
  const std::string f = "wheel_speed." + wheel + ".";
  if (o.teeth < kMinTeeth || o.teeth > kMaxTeeth) {
    throw std::invalid_argument("sensors." + f + "teeth: expected 0 (off) or " +
                                std::to_string(kMinTeeth) + ".." + std::to_string(kMaxTeeth) +
                                ", got " + std::to_string(o.teeth));
  }
  check(o.rate, 1e-3, sensor_rate, f + "rate", "Hz (at most the sensor rate)");
  if (framesEvery(sensor_rate, o.rate) == 0) {
    std::ostringstream msg;
    msg << "sensors." << f << "rate: the CAN rate " << o.rate << " Hz must divide the sensor rate "
        << sensor_rate << " Hz";
    throw std::invalid_argument(msg.str());
  }
  check(o.latency, 0, kMaxLatency, f + "latency", "s");
  check(o.min_speed, 0, kMaxMinSpeed, f + "min_speed", "rad/s");
  check(o.pitch_error, 0, kMaxPitchError, f + "pitch_error", "(fraction of a tooth pitch)");
  check(o.jitter, 0, kMaxJitter, f + "jitter", "s");
  check(o.timer_resolution, 0, kMaxTimerResolution, f + "timer_resolution", "s");
  check(o.signal_resolution, 0, kMaxSignalResolution, f + "signal_resolution", "rad/s");
}

/// Reads the tone-ring keys of `m` over `base` (the wheel_speed defaults for front/rear).
ToneRingOptions readToneRing(const ConfigMap& m, ToneRingOptions o) {
  o.teeth = m.integer("teeth", o.teeth, 0, kMaxTeeth);
  if (o.teeth > 0 && o.teeth < kMinTeeth) {
    m.fail("teeth", "expected 0 (off) or " + std::to_string(kMinTeeth) + ".." +
                        std::to_string(kMaxTeeth) + " teeth");
  }
  o.rate = m.number("rate", o.rate, 1e-3, kMaxRate);
  o.latency = m.number("latency", o.latency, 0, kMaxLatency);
  o.min_speed = m.number("min_speed", o.min_speed, 0, kMaxMinSpeed);
  o.pitch_error = m.number("pitch_error", o.pitch_error, 0, kMaxPitchError);
  o.jitter = m.number("jitter", o.jitter, 0, kMaxJitter);
  o.timer_resolution = m.number("timer_resolution", o.timer_resolution, 0, kMaxTimerResolution);
  o.signal_resolution = m.number("signal_resolution", o.signal_resolution, 0, kMaxSignalResolution);
  return o;
}
}  // namespace

void SensorOptions::validate() const {
  if (!std::isfinite(rate) || rate <= 0 || rate > kMaxRate) {
    std::ostringstream msg;
    msg << "sensors.rate: expected 0 < rate <= " << kMaxRate << " Hz, got " << rate;
    throw std::invalid_argument(msg.str());
  }
  check(noise.ax, 0, kMaxAxNoise, "noise.ax", "m/s^2");
  check(noise.omega1, 0, kMaxOmegaNoise, "noise.omega1", "rad/s");
  check(noise.omega2, 0, kMaxOmegaNoise, "noise.omega2", "rad/s");
  check(bias.ax, -kMaxAxNoise, kMaxAxNoise, "bias.ax", "m/s^2");
  check(bias.omega1, -kMaxOmegaNoise, kMaxOmegaNoise, "bias.omega1", "rad/s");
  check(bias.omega2, -kMaxOmegaNoise, kMaxOmegaNoise, "bias.omega2", "rad/s");
  check(torque_noise_front, 0, kMaxTorqueNoise, "torque_noise.T1", "N m");
  check(torque_noise_rear, 0, kMaxTorqueNoise, "torque_noise.T2", "N m");
  validateToneRing(tone_ring_front, rate, "front");
  validateToneRing(tone_ring_rear, rate, "rear");
  if (tone_ring_front.enabled() && (noise.omega1 != 0.0 || bias.omega1 != 0.0)) {
    throw std::invalid_argument(
        "sensors.noise.omega1 / bias.omega1: must be 0 with a tone-ring front wheel speed (its "
        "errors are the ring's: pitch_error, jitter, timer_resolution, signal_resolution)");
  }
  if (tone_ring_rear.enabled() && (noise.omega2 != 0.0 || bias.omega2 != 0.0)) {
    throw std::invalid_argument(
        "sensors.noise.omega2 / bias.omega2: must be 0 with a tone-ring rear wheel speed (its "
        "errors are the ring's: pitch_error, jitter, timer_resolution, signal_resolution)");
  }
  const AccelerometerOptions& a = accelerometer;
  check(a.scale_error, -kMaxScaleError, kMaxScaleError, "accelerometer.scale_error", "");
  check(a.mounting_pitch, -kMaxPitchDeg * kPi / 180, kMaxPitchDeg * kPi / 180,
        "accelerometer.mounting_pitch", "rad");
  check(a.engine_ratio, 0, kMaxEngineRatio, "accelerometer.engine_ratio", "");
  for (std::size_t i = 0; i < a.orders.size(); ++i) {
    const std::string f = "accelerometer.orders[" + std::to_string(i) + "].";
    check(a.orders[i].order, 1e-3, kMaxOrder, f + "order", "");
    check(a.orders[i].amplitude, 0, kMaxVibration, f + "amplitude", "m/s^2");
  }
  if (!a.orders.empty() && !(a.engine_ratio > 0)) {
    throw std::invalid_argument(
        "sensors.accelerometer.engine_ratio: expected > 0 with engine-order vibration");
  }
  const TorqueErrorOptions& q = torque_error;
  check(q.front_gain, kMinGain, kMaxGain, "torque_error.T1_gain", "");
  check(q.rear_gain, kMinGain, kMaxGain, "torque_error.T2_gain", "");
  check(q.front_lag, 0, kMaxLag, "torque_error.T1_lag", "s");
  check(q.rear_lag, 0, kMaxLag, "torque_error.T2_lag", "s");
}

SensorOptions SensorOptions::fromConfig(const ConfigMap& map) {
  SensorOptions o;
  o.rate = map.number("rate", o.rate, 1e-3, kMaxRate);
  {
    const ConfigMap n = map.map("noise");
    o.noise.ax = n.number("ax", o.noise.ax, 0, kMaxAxNoise);
    o.noise.omega1 = n.number("omega1", o.noise.omega1, 0, kMaxOmegaNoise);
    o.noise.omega2 = n.number("omega2", o.noise.omega2, 0, kMaxOmegaNoise);
    n.finish();
  }
  {
    const ConfigMap b = map.map("bias");
    o.bias.ax = b.number("ax", o.bias.ax, -kMaxAxNoise, kMaxAxNoise);
    o.bias.omega1 = b.number("omega1", o.bias.omega1, -kMaxOmegaNoise, kMaxOmegaNoise);
    o.bias.omega2 = b.number("omega2", o.bias.omega2, -kMaxOmegaNoise, kMaxOmegaNoise);
    b.finish();
  }
  {
    const ConfigMap t = map.map("torque_noise");
    o.torque_noise_front = t.number("T1", o.torque_noise_front, 0, kMaxTorqueNoise);
    o.torque_noise_rear = t.number("T2", o.torque_noise_rear, 0, kMaxTorqueNoise);
    t.finish();
  }
  {
    const ConfigMap w = map.map("wheel_speed");
    const ToneRingOptions common = readToneRing(w, ToneRingOptions{});
    const ConfigMap front = w.map("front");
    o.tone_ring_front = readToneRing(front, common);
    front.finish();
    const ConfigMap rear = w.map("rear");
    o.tone_ring_rear = readToneRing(rear, common);
    rear.finish();
    w.finish();
    const double sensor_rate = o.rate;
    for (const auto& [ring, sub] :
         {std::make_pair(&o.tone_ring_front, &front), std::make_pair(&o.tone_ring_rear, &rear)}) {
      if (ring->enabled() && framesEvery(sensor_rate, ring->rate) == 0) {
        std::ostringstream msg;
        msg << "the CAN rate " << ring->rate << " Hz must divide the sensor rate " << sensor_rate
            << " Hz";
        if (sub->has("rate")) sub->fail("rate", msg.str());
        w.fail(w.has("rate") ? "rate" : "teeth", msg.str());
      }
    }
    const ConfigMap n = map.map("noise"), b = map.map("bias");
    if (o.tone_ring_front.enabled() && (o.noise.omega1 != 0.0 || o.bias.omega1 != 0.0)) {
      (o.noise.omega1 != 0.0 ? n : b)
          .fail("omega1",
                "must be 0 with a tone-ring front wheel speed (sensors.wheel_speed): "
                "its errors are the ring's (pitch_error, jitter, resolutions)");
    }
    if (o.tone_ring_rear.enabled() && (o.noise.omega2 != 0.0 || o.bias.omega2 != 0.0)) {
      (o.noise.omega2 != 0.0 ? n : b)
          .fail("omega2",
                "must be 0 with a tone-ring rear wheel speed (sensors.wheel_speed): "
                "its errors are the ring's (pitch_error, jitter, resolutions)");
    }
  }
  {
    const ConfigMap a = map.map("accelerometer");
    AccelerometerOptions& acc = o.accelerometer;
    acc.scale_error = a.number("scale_error", 0.0, -kMaxScaleError, kMaxScaleError);
    acc.mounting_pitch =
        a.number("mounting_pitch_deg", 0.0, -kMaxPitchDeg, kMaxPitchDeg) * kPi / 180.0;
    acc.engine_ratio = a.number("engine_ratio", 0.0, 0.0, kMaxEngineRatio);
    if (a.has("orders")) {
      const YAML::Node list = a.node("orders");
      if (!list.IsSequence()) a.fail("orders", "expected a list of {order, amplitude} entries");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = a.qualified("orders") + "[" + std::to_string(i) + "]";
        if (!list[i].IsMap()) {
          ConfigMap::failAt(list[i], a.file(), key, "expected a mapping {order, amplitude}");
        }
        const ConfigMap e(list[i], a.file(), key);
        EngineOrder order;
        order.order = e.requiredNumber("order", 1e-3, kMaxOrder);
        order.amplitude = e.requiredNumber("amplitude", 0.0, kMaxVibration);
        e.finish();
        acc.orders.push_back(order);
      }
      if (!acc.orders.empty() && !(acc.engine_ratio > 0)) {
        a.fail(a.has("engine_ratio") ? "engine_ratio" : "orders",
               "engine-order vibration needs engine_ratio > 0 (crank revolutions per rear-wheel "
               "revolution)");
      }
    } else {
      a.allow("orders");
    }
    a.finish();
  }
  {
    const ConfigMap q = map.map("torque_error");
    TorqueErrorOptions& e = o.torque_error;
    e.front_gain = q.number("T1_gain", e.front_gain, kMinGain, kMaxGain);
    e.front_lag = q.number("T1_lag", e.front_lag, 0.0, kMaxLag);
    e.rear_gain = q.number("T2_gain", e.rear_gain, kMinGain, kMaxGain);
    e.rear_lag = q.number("T2_lag", e.rear_lag, 0.0, kMaxLag);
    q.finish();
  }
  map.finish();
  o.validate();
  return o;
}

double GaussianNoise::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u in (0, 1): 53 random bits, offset by half an ulp so that u > 0 (log(u) finite).
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * kScale;
  const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * kScale;
  // Box-Muller: z0 = sqrt(-2 ln u1) cos(2 pi u2), z1 = sqrt(-2 ln u1) sin(2 pi u2).
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 6.283185307179586476925 * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

double GaussianNoise::uniform() {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  return (static_cast<double>(rng_() >> 11) + 0.5) * kScale;
}

std::uint64_t SensorModel::errorSeed(std::uint64_t seed) {
  // splitmix64 of the seed: a stream unrelated to mt19937_64(seed).
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

SensorModel::SensorModel(const SensorOptions& options, std::uint64_t seed,
                         const SensorEnvironment& environment)
    : options_(options), env_(environment), noise_(seed), errors_(errorSeed(seed)) {
  options_.validate();
  // Fixed draw order of the second stream: front ring, rear ring, vibration phases.
  initToneRing(options_.tone_ring_front, &ring_front_);
  initToneRing(options_.tone_ring_rear, &ring_rear_);
  for (std::size_t i = 0; i < options_.accelerometer.orders.size(); ++i) {
    order_phase_.push_back(2.0 * kPi * errors_.uniform());
  }
}

void SensorModel::initToneRing(const ToneRingOptions& o, ToneRing* ring) {
  ring->o = o;
  if (!o.enabled()) return;
  ring->pitch = 2.0 * kPi / o.teeth;
  ring->phase = ring->pitch * errors_.uniform();
  ring->tooth_error.resize(static_cast<std::size_t>(o.teeth));
  for (double& e : ring->tooth_error) {
    // Clamped to 2.5 sigma (<= 0.5 of a pitch): the edges keep their order.
    const double z = std::clamp(errors_.next(), -2.5, 2.5);
    e = o.pitch_error * z;
  }
  ring->value = kNaN;
  ring->frame_every = framesEvery(options_.rate, o.rate);
}

double SensorModel::toneRing(ToneRing* r, double t, double dt, double omega_prev, double omega) {
  const ToneRingOptions& o = r->o;
  // Edges crossed since the last sample: true angle by the trapezoid rule, edge time by linear
  // interpolation of the angle between the samples.
  if (n_ > 0) {
    const double a0 = r->angle;
    const double a1 = a0 + 0.5 * (omega_prev + omega) * dt;
    for (;;) {
      const std::size_t tooth = static_cast<std::size_t>(r->next_edge % o.teeth);
      const double edge =
          r->phase + (static_cast<double>(r->next_edge) + r->tooth_error[tooth]) * r->pitch;
      if (!(edge <= a1) || !(a1 > a0)) break;
      double te = (t - dt) + dt * (edge - a0) / (a1 - a0);
      if (o.jitter > 0) te += o.jitter * errors_.next();
      if (o.timer_resolution > 0) te = std::floor(te / o.timer_resolution) * o.timer_resolution;
      ++r->next_edge;
      if (!r->has_ref) {
        r->has_ref = true;
        r->t_ref = r->t_last = te;
      } else if (te > r->t_last) {
        r->t_last = te;
        ++r->new_edges;
      } else {
        ++r->new_edges;  // same time stamp (timer resolution): counted, no new time
      }
    }
    r->angle = a1;
  }
  // A frame at every frame_every-th sample.
  if (n_ % r->frame_every == 0) {
    double v = kNaN;
    if (r->new_edges > 0 && r->t_last > r->t_ref) {
      v = r->new_edges * r->pitch / (r->t_last - r->t_ref);
      r->t_ref = r->t_last;
      r->new_edges = 0;
    } else if (r->has_ref && std::isfinite(r->value) && t > r->t_last) {
      v = std::min(r->value, r->pitch / (t - r->t_last));  // no new edge: the speed decays
    }
    r->value = v;
    double out = v;
    if (!(out >= o.min_speed)) out = kNaN;  // also NaN stays NaN
    if (std::isfinite(out) && o.signal_resolution > 0) {
      out = std::round(out / o.signal_resolution) * o.signal_resolution;
    }
    r->queue.emplace_back(t + o.latency, out);
  }
  // The frame due now (at most one per sample: the CAN rate divides the sensor rate).
  const double tol = 1e-9 / options_.rate;
  if (!r->queue.empty() && r->queue.front().first <= t + tol) {
    const double v = r->queue.front().second;
    r->queue.pop_front();
    return v;
  }
  return kNaN;
}

double SensorModel::lag(double tau, double dt, double u, double* y) const {
  if (tau <= 0.0 || n_ == 0) {
    *y = u;
  } else {
    *y += (1.0 - std::exp(-dt / tau)) * (u - *y);
  }
  return *y;
}

Sample SensorModel::measure(double t, double torque_front, double torque_rear, double ax,
                            double omega1, double omega2) {
  const double n_ax = noise_.next(), n_w1 = noise_.next(), n_w2 = noise_.next();
  const double n_t1 = noise_.next(), n_t2 = noise_.next();
  const double dt = n_ > 0 ? t - t_prev_ : 0.0;
  Sample s;
  s.t = t;
  const AccelerometerOptions& acc = options_.accelerometer;
  if (!acc.hasErrors() && env_.road.flat()) {
    s.ax = ax + options_.bias.ax + options_.noise.ax * n_ax;
  } else {
    const double theta = env_.road.angleAt(t), phi = acc.mounting_pitch, g = env_.gravity;
    const double fx = ax + g * std::sin(theta), fz = g * std::cos(theta);
    double reading = (1.0 + acc.scale_error) * (fx * std::cos(phi) + fz * std::sin(phi));
    if (!acc.orders.empty()) {
      if (n_ > 0) engine_angle_ += acc.engine_ratio * 0.5 * (omega2_prev_ + omega2) * dt;
      for (std::size_t i = 0; i < acc.orders.size(); ++i) {
        reading += acc.orders[i].amplitude *
                   std::sin(acc.orders[i].order * engine_angle_ + order_phase_[i]);
      }
    }
    s.ax = reading + options_.bias.ax + options_.noise.ax * n_ax;
  }
  if (ring_front_.o.enabled()) {
    s.omega1 = toneRing(&ring_front_, t, dt, omega1_prev_, omega1);
  } else {
    s.omega1 = omega1 + options_.bias.omega1 + options_.noise.omega1 * n_w1;
  }
  if (ring_rear_.o.enabled()) {
    s.omega2 = toneRing(&ring_rear_, t, dt, omega2_prev_, omega2);
  } else {
    s.omega2 = omega2 + options_.bias.omega2 + options_.noise.omega2 * n_w2;
  }
  const TorqueErrorOptions& q = options_.torque_error;
  if (!q.hasErrors()) {
    s.T1 = torque_front + options_.torque_noise_front * n_t1;
    s.T2 = torque_rear + options_.torque_noise_rear * n_t2;
  } else {
    const double y1 = lag(q.front_lag, dt, torque_front, &torque_front_lagged_);
    const double y2 = lag(q.rear_lag, dt, torque_rear, &torque_rear_lagged_);
    s.T1 = q.front_gain * y1 + options_.torque_noise_front * n_t1;
    s.T2 = q.rear_gain * y2 + options_.torque_noise_rear * n_t2;
  }
  ++n_;
  t_prev_ = t;
  omega1_prev_ = omega1;
  omega2_prev_ = omega2;
  return s;
}

}  // namespace motomu
