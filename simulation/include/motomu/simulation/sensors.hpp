#pragma once
/// @file sensors.hpp
/// Production-bike sensors on the plant: longitudinal acceleration a_x (= dv_x/dt of the plant),
/// wheel speeds omega_1, omega_2, and the applied torques T_1, T_2, each with additive white
/// Gaussian noise and an optional constant bias, sampled at a configurable rate. Seeded: the
/// same seed gives a bit-identical log (own Box-Muller on std::mt19937_64, so the sequence does
/// not depend on the standard library's std::normal_distribution).
///
/// Production-bike errors, each off by default (an options struct at its defaults leaves the
/// readings bit-identical to the plain model): ABS tone-ring wheel speeds sent in CAN frames,
/// accelerometer scale error, mounting pitch, road-grade gravity and engine-order vibration,
/// torque gain errors and lags. Their random parts (tooth pitch errors, ring phases, edge
/// jitter, vibration phases) come from a second generator seeded from the same seed, so the
/// five normals per sample of the plain model are unchanged. Typical values: docs/sensors.md.

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "motomu/estimation/sample.hpp"
#include "motomu/simulation/road.hpp"

namespace motomu {

class ConfigMap;

/// Per-channel values of the measured signals.
struct SensorChannels {
  double ax = 0.0;      ///< m/s^2
  double omega1 = 0.0;  ///< rad/s
  double omega2 = 0.0;  ///< rad/s
};

/// ABS wheel-speed sensor on a tone ring (one wheel). Tooth edges pass the sensor at the
/// angles phi_k = phi_0 + (k + e_(k mod N)) 2 pi / N of the true wheel angle phi(t) =
/// integral of omega dt (phi_0 uniform per seed, e_j ~ N(0, pitch_error) fixed per tooth and
/// seed); each edge time gets jitter and is quantised to the timer resolution. At every CAN
/// frame (rate) the ECU computes
///   omega = n (2 pi / N) / (t_last - t_ref)
/// from the n edges since the last edge t_ref used by the previous frame; with no new edge it
/// sends min(previous value, (2 pi / N) / (t_frame - t_ref)) (the speed decays while edges
/// stop); below min_speed the frame carries no value (NaN). The value is rounded to
/// signal_resolution and appears in the log at the first sample at or after t_frame +
/// latency; every other sample has NaN for this wheel.
struct ToneRingOptions {
  int teeth = 0;                   ///< tooth count N; 0 = no tone ring (Gaussian model)
  double rate = 100.0;             ///< Hz, CAN frame rate; must divide the sensor rate
  double latency = 0.0;            ///< s, from the frame's computation to the log
  double min_speed = 0.0;          ///< rad/s, below it no value (NaN)
  double pitch_error = 0.0;        ///< sigma of the tooth edge positions, fraction of a pitch
  double jitter = 0.0;             ///< s, sigma of the edge time noise
  double timer_resolution = 0.0;   ///< s, edge time stamps floor(t / res) res; 0 = exact
  double signal_resolution = 0.0;  ///< rad/s, CAN signal quantum; 0 = exact
  bool enabled() const { return teeth > 0; }
};

/// A vibration component of the accelerometer at an engine order.
struct EngineOrder {
  double order = 1.0;      ///< multiple of the crankshaft frequency
  double amplitude = 0.0;  ///< m/s^2, after the sensor's anti-alias filter
};

/// Accelerometer errors. With theta the road grade and phi the mounting pitch (nose up):
///   a_x,meas = (1 + scale_error) ((dv_x/dt + g sin theta) cos phi + g cos theta sin phi)
///              + sum_k A_k sin(o_k psi_e + psi_k) + bias + noise,
/// psi_e = engine_ratio * integral of omega_2 dt (clutch engaged, one gear), psi_k uniform per
/// seed. The grade's term is always there (it is physics, not an error): flat road, 0.
struct AccelerometerOptions {
  double scale_error = 0.0;         ///< relative
  double mounting_pitch = 0.0;      ///< rad, > 0 nose up
  double engine_ratio = 0.0;        ///< crank revolutions per rear-wheel revolution
  std::vector<EngineOrder> orders;  ///< vibration components (need engine_ratio > 0)
  bool hasErrors() const { return scale_error != 0.0 || mounting_pitch != 0.0 || !orders.empty(); }
};

/// What the bike believes about its torques: logged T_i = gain_i y_i + noise, with y_i the
/// first-order lag (time constant lag_i) of the applied torque at the samples,
///   y_k = y_(k-1) + (1 - exp(-dt / lag)) (T_k - y_(k-1)),  y_0 = T_0.
/// The plant always gets the applied torque. gain < 1: the bike underestimates its torque.
struct TorqueErrorOptions {
  double front_gain = 1.0;  ///< T1_gain: brake torque from caliper pressure (pad friction)
  double front_lag = 0.0;   ///< T1_lag, s
  double rear_gain = 1.0;   ///< T2_gain: drive torque from the engine map
  double rear_lag = 0.0;    ///< T2_lag, s
  bool hasErrors() const {
    return front_gain != 1.0 || front_lag != 0.0 || rear_gain != 1.0 || rear_lag != 0.0;
  }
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
  /// Tone-ring wheel speeds (front = wheel 1, rear = wheel 2). A tone-ring wheel has no
  /// Gaussian noise or bias of its own (noise.omega_i and bias.omega_i must be 0).
  ToneRingOptions tone_ring_front, tone_ring_rear;
  AccelerometerOptions accelerometer;
  TorqueErrorOptions torque_error;

  void validate() const;  ///< throws std::invalid_argument naming the field
  /// Keys: rate, noise {ax, omega1, omega2}, bias {ax, omega1, omega2},
  /// torque_noise {T1, T2}, wheel_speed {teeth, rate, latency, min_speed, pitch_error, jitter,
  /// timer_resolution, signal_resolution, front {...}, rear {...}} (both wheels; front/rear
  /// override single keys), accelerometer {scale_error, mounting_pitch_deg, engine_ratio,
  /// orders [{order, amplitude}]}, torque_error {T1_gain, T1_lag, T2_gain, T2_lag}; strict
  /// (unknown keys, out-of-range values: InputError).
  static SensorOptions fromConfig(const ConfigMap& map);
};

/// What the sensors see of the world besides the plant's signals: the road grade (a_x) and g.
struct SensorEnvironment {
  RoadProfile road;
  double gravity = 9.81;  ///< m/s^2 (the bike's)
};

/// Standard normal numbers: std::mt19937_64 -> uniform (0, 1) with 53 bits -> Box-Muller
/// (both values of each pair used). Independent of the standard library's distributions.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : rng_(seed) {}
  double next();
  /// Uniform in (0, 1), 53 bits (independent of the normal pairs' spare).
  double uniform();

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Turns true signals into a Sample. Draws exactly five normals per sample (a_x, omega_1,
/// omega_2, T_1, T_2, in this order) whatever the sigmas, so changing one channel's sigma does
/// not change the noise sequence of the others. Stateful (tone rings, torque lags, engine
/// angle): call measure() once per sample, in time order.
class SensorModel {
 public:
  SensorModel(const SensorOptions& options, std::uint64_t seed,
              const SensorEnvironment& environment = {});
  Sample measure(double t, double torque_front, double torque_rear, double ax, double omega1,
                 double omega2);
  const SensorOptions& options() const { return options_; }

  /// The seed of the second generator (production errors) derived from `seed`.
  static std::uint64_t errorSeed(std::uint64_t seed);

 private:
  /// One tone-ring channel's state.
  struct ToneRing {
    ToneRingOptions o;
    std::vector<double> tooth_error;              ///< e_j, fraction of a pitch
    double pitch = 0.0;                           ///< 2 pi / N
    double phase = 0.0;                           ///< phi_0
    double angle = 0.0;                           ///< true phi at the last sample
    long long next_edge = 0;                      ///< index k of the next edge
    bool has_ref = false;                         ///< an edge has been seen
    double t_ref = 0.0;                           ///< last edge used by the previous frame
    double t_last = 0.0;                          ///< latest edge
    int new_edges = 0;                            ///< edges after t_ref
    double value = 0.0;                           ///< last frame's speed (NaN if none)
    int frame_every = 1;                          ///< samples per frame
    std::deque<std::pair<double, double>> queue;  ///< (release time, value)
  };
  void initToneRing(const ToneRingOptions& o, ToneRing* ring);
  double toneRing(ToneRing* ring, double t, double dt, double omega_prev, double omega);
  double lag(double tau, double dt, double u, double* y) const;

  SensorOptions options_;
  SensorEnvironment env_;
  GaussianNoise noise_;
  GaussianNoise errors_;  ///< second stream: production errors only
  long long n_ = 0;       ///< samples measured
  double t_prev_ = 0.0, omega1_prev_ = 0.0, omega2_prev_ = 0.0;
  double torque_front_lagged_ = 0.0, torque_rear_lagged_ = 0.0;
  double engine_angle_ = 0.0;
  std::vector<double> order_phase_;
  ToneRing ring_front_, ring_rear_;
};

}  // namespace motomu
