#pragma once
/// @file scenario.hpp
/// A simulation scenario: bike, tyres, initial speed, duration, step, sensors, manoeuvre,
/// friction schedule, seed. Read strictly from YAML (unknown keys, wrong types and out-of-range
/// values are InputErrors naming file, line and key). Format: docs/plant.md.

#include <cstdint>
#include <string>
#include <vector>

#include "motomu/simulation/manoeuvre.hpp"
#include "motomu/simulation/plant.hpp"
#include "motomu/simulation/road.hpp"
#include "motomu/simulation/sensors.hpp"
#include "motomu/simulation/surface.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace YAML {
class Node;  // overrides of fromYamlFile (parsing code includes yaml-cpp)
}  // namespace YAML

namespace motomu {

/// Effective rolling radii of the plant relative to the bike file's (which the estimators
/// use): r_i,plant = (1 + e_i) r_i. Wear, pressure and speed growth; see docs/sensors.md.
struct RadiusError {
  double front = 0.0;  ///< e_1, relative
  double rear = 0.0;   ///< e_2, relative
  bool any() const { return front != 0.0 || rear != 0.0; }
};

struct Scenario {
  std::string source;       ///< YAML file it was read from ("" if built in code)
  std::string name;         ///< `name:` (default: the file stem)
  std::string description;  ///< `description:` (free text)
  std::string bike_file, front_tyre_file, rear_tyre_file;  ///< resolved paths
  BikeParameters bike;
  MfTyre front_tyre, rear_tyre;  ///< as read (LMUX from the file; the schedule overrides it)
  double initial_speed = 20.0;   ///< m/s, wheels free rolling at t = 0
  double duration = 96.0;        ///< s
  PlantOptions plant;            ///< `step` (h), `v_min`, `lift_off` from the YAML, rest defaults
  SensorOptions sensors;
  ManoeuvreOptions manoeuvre;
  std::vector<FrictionStep> friction;  ///< lambda_mux schedule (1 before the first entry)
  /// Time-varying plant tyre scaling factors (`tyre_schedule: [{t, tyre, LKX: ...}]`, e.g. a
  /// warm-up; applied over the constant front/rear_tyre_scaling). Empty: none.
  std::vector<TyreScalingPoint> tyre_schedule;
  RadiusError radius_error;  ///< plant radii vs the bike file's (0: none)
  RoadProfile road;          ///< grade the plant feels and a_x sees (flat: none)
  /// Surfaces and water heights (`road: {segments, surfaces}`); when given, `friction` is its
  /// frictionSchedule() (the two keys exclude each other). Empty: no surface road.
  SurfaceRoad surface;
  std::uint64_t seed = 1;

  /// Top-level keys: name, description, bike, front_tyre, rear_tyre (paths relative to the
  /// scenario file; defaults data/bikes/sport_tourer.yaml, data/tyres/front_120_70_ZR17.tir,
  /// data/tyres/rear_180_55_ZR17.tir), front_tyre_scaling / rear_tyre_scaling {NAME: value}
  /// (setTyreScaling, each value in [0, 10]), initial_speed, duration, step, v_min,
  /// lift_off (clamp | stop: PlantOptions::stop_on_lift_off), sensors {...},
  /// manoeuvre {...}, friction [{t, lambda_mux}, ...], tyre_schedule [{t, tyre: front|rear|
  /// both, FACTOR: value, ...}, ...] (TyreScalingSchedule), radius_error {front, rear},
  /// road {grade: [{t, percent}, ...], segments: [{t, surface, water_mm}, ...],
  /// surfaces: {NAME: {mu_dry, mu_wet, water_scale_mm}}}, seed.
  static Scenario fromYamlFile(const std::string& path);
  /// The file with `overrides` merged into it first (mappings key by key, recursively; any
  /// other value replaces): a variant of a scenario (suite `scenarios: [{file, name, set}]`).
  /// Errors name `path` and the key; line numbers of overridden keys are those of the node
  /// `overrides` came from.
  static Scenario fromYamlFile(const std::string& path, const YAML::Node& overrides);

  /// The bike the plant simulates: `bike` with the radius errors applied.
  BikeParameters plantBike() const;
  /// The road and gravity the sensors see.
  SensorEnvironment sensorEnvironment() const;
  /// The shipped bike and tyres, a 96 s e = 0.8 sawtooth at 20 m/s, no friction steps.
  static Scenario defaults();

  /// Overrides a Magic Formula scaling factor of the plant's tyres (`which`: "front", "rear"
  /// or "both"; names as MfTyre::setScaling: LFZO, LCX, LEX, LKX, LHX, LVX). LMUX is the road
  /// and belongs to the friction schedule: it is rejected here. Throws std::invalid_argument
  /// naming the factor (YAML `front_tyre_scaling` / `rear_tyre_scaling`, CLI
  /// `motomu simulate --scale [front:|rear:]NAME=VALUE`).
  void setTyreScaling(const std::string& which, const std::string& name, double value);
  /// Overrides the excitation (CLI --excitation, harness sweeps). Throws std::invalid_argument
  /// if the manoeuvre has no excitation or e is outside [0.01, 1].
  void setExcitation(double e);
  /// Number of plant steps per sensor sample (rate must divide 1/step).
  int decimation() const;
  /// Memory a simulation of this scenario holds, bytes: duration x sensors.rate log rows of
  /// a Sample and a TruthSample, twice (the harness keeps the noise-free run and one resampled
  /// log).
  double estimatedLogBytes() const;
  /// Largest estimatedLogBytes() a scenario may need: half the physical memory (a run that
  /// cannot fit is refused before it starts instead of ending in std::bad_alloc).
  static double memoryBudgetBytes();
  /// Throws std::invalid_argument naming the first bad field (including a run whose
  /// estimatedLogBytes() exceeds memoryBudgetBytes()).
  void validate() const;
};

}  // namespace motomu
