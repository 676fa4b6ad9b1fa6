/// @file sensors.cpp
#include "motomu/models/sensors.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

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

SensorModel::SensorModel(const SensorOptions& options, std::uint64_t seed)
    : options_(options), noise_(seed) {
  options_.validate();
}

Sample SensorModel::measure(double t, double torque_front, double torque_rear, double ax,
                            double omega1, double omega2) {
  const double n_ax = noise_.next(), n_w1 = noise_.next(), n_w2 = noise_.next();
  const double n_t1 = noise_.next(), n_t2 = noise_.next();
  Sample s;
  s.t = t;
  s.ax = ax + options_.bias.ax + options_.noise.ax * n_ax;
  s.omega1 = omega1 + options_.bias.omega1 + options_.noise.omega1 * n_w1;
  s.omega2 = omega2 + options_.bias.omega2 + options_.noise.omega2 * n_w2;
  s.T1 = torque_front + options_.torque_noise_front * n_t1;
  s.T2 = torque_rear + options_.torque_noise_rear * n_t2;
  return s;
}

}  // namespace motomu
