#pragma once
/// @file sensors.hpp
/// Production-bike sensors on the plant: longitudinal acceleration a_x (= dv_x/dt of the plant),
/// wheel speeds omega_1, omega_2, and the applied torques T_1, T_2, each with additive white
/// Gaussian noise and an optional constant bias, sampled at a configurable rate. Seeded: the
/// same seed gives a bit-identical log (own Box-Muller on std::mt19937_64, so the sequence does
/// not depend on the standard library's std::normal_distribution).

#include <cstdint>
#include <random>

#include "motomu/models/config.hpp"
#include "motomu/models/estimator.hpp"

namespace motomu {

/// Per-channel values of the measured signals.
struct SensorChannels {
  double ax = 0.0;      ///< m/s^2
  double omega1 = 0.0;  ///< rad/s
  double omega2 = 0.0;  ///< rad/s
};

struct SensorOptions {
  double rate = 1000.0;  ///< Hz; must divide the plant rate 1/h (decimation by an integer)
  /// Noise standard deviations. Defaults: a MEMS accelerometer after the usual 50-100 Hz
  /// anti-alias filter (0.05 m/s^2) and ABS wheel-speed sensors (0.05 rad/s, about 0.015 m/s
  /// at the contact); see docs/plant.md.
  SensorChannels noise{0.05, 0.05, 0.05};
  SensorChannels bias{0.0, 0.0, 0.0};  ///< constant offsets
  double torque_noise_front = 0.0;     ///< N m, sigma of the logged T_1 (applied T_1 is exact)
  double torque_noise_rear = 0.0;      ///< N m, sigma of the logged T_2

  void validate() const;  ///< throws std::invalid_argument naming the field
  /// Keys: rate, noise {ax, omega1, omega2}, bias {ax, omega1, omega2},
  /// torque_noise {T1, T2}; strict (unknown keys, out-of-range values: InputError).
  static SensorOptions fromConfig(const ConfigMap& map);
};

/// Standard normal numbers: std::mt19937_64 -> uniform (0, 1) with 53 bits -> Box-Muller
/// (both values of each pair used). Independent of the standard library's distributions.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : rng_(seed) {}
  double next();

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Turns true signals into a Sample. Draws exactly five normals per sample (a_x, omega_1,
/// omega_2, T_1, T_2, in this order) whatever the sigmas, so changing one channel's sigma does
/// not change the noise sequence of the others.
class SensorModel {
 public:
  SensorModel(const SensorOptions& options, std::uint64_t seed);
  Sample measure(double t, double torque_front, double torque_rear, double ax, double omega1,
                 double omega2);
  const SensorOptions& options() const { return options_; }

 private:
  SensorOptions options_;
  GaussianNoise noise_;
};

}  // namespace motomu
