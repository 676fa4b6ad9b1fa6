#pragma once
/// @file simulation.hpp
/// Runs a Scenario: plant + manoeuvre + sensors -> MeasurementLog with truth, events, friction
/// steps and the per-segment excitation achieved.
///
/// True friction potential (the log column `mu_max`, the reference of all metrics):
///   mu_max(t) = lambda_mux(t) * (mu_peak,1(F_z1,static) + mu_peak,2(F_z2,static)) / 2,
/// mu_peak,i = D_x/F_z of tyre i (peakFriction) at LMUX = 1 and its static load
/// (Plant::muMax()). See docs/plant.md.

#include <string>
#include <vector>

#include "motomu/models/log.hpp"
#include "motomu/models/scenario.hpp"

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
};

/// Runs the scenario. Deterministic: the same scenario and seed give a bit-identical result.
/// Throws std::invalid_argument for an invalid scenario.
SimulationResult simulate(const Scenario& scenario);

/// The one-screen summary printed by `motomu simulate`.
std::string formatSummary(const Scenario& scenario, const SimulationResult& result);

}  // namespace motomu
