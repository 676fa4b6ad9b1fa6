#pragma once
/// @file simulation.hpp
/// Runs a Scenario: plant + manoeuvre + sensors -> MeasurementLog with truth, events, friction
/// steps and the per-segment excitation achieved.
///
/// True friction potential (the log column `mu_max`, the reference of all metrics):
///   mu_max(t) = lambda_mux(t) * (mu_peak,1(F_z1,static) + mu_peak,2(F_z2,static)) / 2,
/// mu_peak,i = D_x/F_z of tyre i (peakFriction) at LMUX = 1 and its static load
/// (Plant::muMax()). See docs/plant.md.

#include <cstdint>
#include <string>
#include <vector>

#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"

namespace motomu {

enum class SimulationEventType {
  kWheelie,   ///< F_z1 <= 0: the front wheel lifts
  kStoppie,   ///< F_z2 <= 0: the rear wheel lifts
  kWheelLock  ///< the brake holds omega_i = 0 while v_x > PlantOptions::lock_speed
};
const char* toString(SimulationEventType type);

/// A wheelie, stoppie or wheel lock, from its first to its last sample. With
/// PlantOptions::stop_on_lift_off a wheelie/stoppie ends the run (t_end = t).
struct SimulationEvent {
  SimulationEventType type = SimulationEventType::kWheelie;
  double t = 0.0;      ///< s, first sample (or plant step) where it holds
  int wheel = 1;       ///< the wheel concerned (1 = front, 2 = rear)
  double vx = 0.0;     ///< m/s at t
  double t_end = 0.0;  ///< s, first sample where it no longer holds (end of run if ongoing)
};

/// One instantaneous change of lambda_mux as applied (first plant step at or after its time).
struct FrictionChange {
  double t = 0.0;
  double lambda_before = 1.0, lambda_after = 1.0;
  double mu_max_before = 0.0, mu_max_after = 0.0;
};

struct SimulationResult {
  MeasurementLog log;  ///< sensor samples and truth (same length)
  std::vector<SimulationEvent> events;
  std::vector<FrictionChange> friction_steps;
  std::vector<SegmentResult> segments;  ///< sawtooth/braking ramps (empty for others)
  bool stopped_early = false;           ///< a wheelie/stoppie ended the run before `duration`
  double t_end = 0.0;                   ///< s, time of the last logged sample
  double v_min = 0.0, v_max = 0.0;      ///< true speed range over the run, m/s
  double mu_reference = 0.0;            ///< mu_max at lambda = 1
  long long plant_steps = 0, substeps = 0, load_evaluations = 0;  ///< effort counters
  int decimation = 1;                                             ///< plant steps per logged sample
  /// true for simulateTruth(): the samples are the exact signals (no noise, no bias).
  bool noise_free = false;
  std::string truth_key;  ///< truthKey() of the scenario that produced it
};

/// Runs the scenario. Deterministic: the same scenario and seed give a bit-identical result.
/// Throws std::invalid_argument for an invalid scenario.
SimulationResult simulate(const Scenario& scenario);

/// Simulating many seeds of one scenario (the benchmark harness: 20 seeds per excitation).
/// The plant trajectory never depends on the seed: the manoeuvres read the plant's true state,
/// never a sensor sample, and the plant always gets the exact torques (torque noise only enters
/// the logged T_1, T_2). So the truth can be simulated once and the sensor log produced per
/// seed, bit-identical to simulate() with that seed:
///
///   const SimulationResult truth = simulateTruth(scenario);        // once, ~0.38 s
///   for (seed : seeds) {
///     SimulationResult r = resample(scenario, truth, seed);        // ~13 ms: noise only
///     // r == simulate(scenario with .seed = seed), bit for bit (test SimulateTruth.*)
///   }
///
/// simulateTruth(): simulate() without the sensor model: log.samples hold the exact signals
/// the sensors would be given (applied T_1, T_2, a_x = dv_x/dt, omega_1, omega_2), truth,
/// events, segments, friction steps as simulate(); noise_free = true. Does not depend on
/// scenario.seed, sensors.noise or sensors.bias.
SimulationResult simulateTruth(const Scenario& scenario);

/// True if resample() is allowed for the scenario: no torque noise, or an open-loop manoeuvre
/// (isOpenLoop). This is the conservative contract asked for by the harness: with torque noise
/// and a closed-loop manoeuvre, call simulate() per seed.
bool resamplingIsExact(const Scenario& scenario);

/// The simulate() result for `seed`, built from `truth` = simulateTruth(scenario') where
/// scenario' may differ from `scenario` only in seed, sensors.noise, sensors.bias,
/// sensors.torque_noise and the production sensor errors (tone rings, accelerometer, torque
/// errors: none shapes the trajectory; radius errors and the road do, they are in truthKey). The
/// `seed` argument is used, not scenario.seed. Throws std::invalid_argument if
/// !resamplingIsExact(scenario), if `truth` is not noise-free (a simulate() result) or was
/// simulated for another scenario (truthKey).
SimulationResult resample(const Scenario& scenario, const SimulationResult& truth,
                          std::uint64_t seed);

/// The sensor readings of `exact` signals (simulateTruth()'s samples) for `seed`: the sensor
/// model of simulate(), called in the same order on the same values. Cheaper than resample()
/// when the caller keeps the truth columns of the noise-free result. `environment`: the
/// scenario's road and gravity (Scenario::sensorEnvironment(); the default is a flat road).
std::vector<Sample> applySensors(const SensorOptions& options, const std::vector<Sample>& exact,
                                 std::uint64_t seed, const SensorEnvironment& environment = {});

/// Identity of what shapes a trajectory and its sample grid: bike, tyres (incl. scaling
/// factors), initial speed, duration, step, v_min, lift_off, manoeuvre, friction schedule,
/// sensor rate, radius errors and road grade (only when set); not the seed, noise, bias or the
/// sensor errors.
std::string truthKey(const Scenario& scenario);

/// The one-screen summary printed by `motomu simulate`.
std::string formatSummary(const Scenario& scenario, const SimulationResult& result);

}  // namespace motomu
