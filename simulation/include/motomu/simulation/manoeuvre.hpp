#pragma once
/// @file manoeuvre.hpp
/// Manoeuvres: the torque inputs T_1 (front brake, <= 0) and T_2 (rear drive) applied to the
/// plant, computed at every plant step and held over it (zero-order hold).
///   - sawtooth: the paper's alternating ramps (rear drive, then front brake), peaks chosen by
///     shooting so that |mu_i| = F_xi/F_zi at the end of each ramp equals e times the tyre's
///     true peak friction, capped at the wheelie/stoppie limits; drag compensation keeps the
///     speed in a band. See docs/plant.md.
///   - constant_speed, coast_down, braking (front brake ramp to e or to a torque, then held),
///     torque_csv (t,T1,T2 file, linear interpolation).

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "motomu/simulation/plant.hpp"

namespace motomu {

class ConfigMap;

enum class ManoeuvreType { kSawtooth, kConstantSpeed, kCoastDown, kBraking, kTorqueCsv };
const char* toString(ManoeuvreType type);  ///< the YAML name ("sawtooth", ...)

/// Which friction level a sawtooth ramp aims its end-of-ramp |mu_i| at.
enum class RampFriction {
  kEnd,  ///< lambda_mux at the end of the ramp (the paper's sawtooth)
  /// The lowest lambda_mux the ramp meets: a ramp across an upward friction step never asks
  /// the low-friction part for more than e of its grip (identical to kEnd for a ramp without a
  /// step inside it).
  kLowest
};

/// The paper's sawtooth (Klinger et al., Fig. 2).
struct SawtoothOptions {
  double segment = 2.0;  ///< s, duration of each drive and each brake ramp
  /// s, a constant-speed lead-in before the first ramp (0: the first drive ramp starts at
  /// t = 0). During it T_2 = r_2 max(0, F_res(v) + m_eff speed_gain (v_ref - v)) with drag
  /// compensation on, no torque without; the ramps then start at start_delay + k segment
  /// (rounded to the plant step), which shifts the sawtooth against the friction schedule
  /// (the harness's `random_start_phase`).
  double start_delay = 0.0;
  RampFriction ramp_friction = RampFriction::kEnd;  ///< the friction a ramp aims at
  /// The target is capped at margin * the wheelie (mu_2 = b/h) or stoppie (mu_1 = a/h) limit.
  double wheelie_margin = 0.95;
  bool drag_compensation = true;
  /// Drag compensation during drive segments, added to the ramp:
  ///   T_comp = r_2 min(max_compensation F_target, max(0, drag_factor F_res(v_x)
  ///            + m speed_gain (v_ref - v_start))),
  /// v_ref = initial speed, v_start = speed at the start of the segment, F_target the
  /// quasi-static end-of-ramp force. drag_factor 4: the shooting keeps the end-of-ramp force at
  /// its target, so only half of a constant extra force adds impulse, and F_res acts over both
  /// segments of a pair. The limit keeps a ramp (from T_comp to the peak) at low friction.
  double drag_factor = 4.0;
  double speed_gain = 1.0;        ///< 1/s (= 2/segment: cancels a deviation in about one pair)
  double max_compensation = 0.5;  ///< fraction of the end-of-ramp target force
  double tolerance = 1e-3;        ///< shooting stops when |mu_end/target - 1| <= tolerance
  int max_iterations = 8;         ///< shooting simulations per segment (at most)
  void validate() const;          ///< throws std::invalid_argument
};

/// Front-brake manoeuvre: T_1 ramps from 0 at `start` over `ramp` seconds to the torque that
/// reaches e (shooting, as the sawtooth) or to `torque`, then stays there.
struct BrakingOptions {
  double start = 1.0;  ///< s
  double ramp = 2.0;   ///< s (0 with `torque`: a step)
  double torque = 0;   ///< N m brake torque magnitude; 0 means "ramp to the excitation"
  void validate() const;
};

/// Speed hold with the rear drive: T_2 = r_2 max(0, F_res(v) + m_eff k (v_ref - v)),
/// m_eff = m + I_1/r_1^2 + I_2/r_2^2.
struct ConstantSpeedOptions {
  double speed = -1;  ///< m/s; < 0 means the initial speed
  double gain = 1.0;  ///< k, 1/s
  void validate() const;
};

/// Torques from a CSV file with columns t,T1,T2 (any order, no others; N m, s), linearly
/// interpolated, held before the first and after the last row.
class TorqueTable {
 public:
  /// Strict: non-numeric/NaN/infinite fields, wrong field counts, non-increasing t, missing or
  /// unknown columns and empty files throw InputError naming file, line and column.
  static TorqueTable fromCsvFile(const std::string& path);
  TorqueTable() = default;
  /// Linear interpolation; throws std::invalid_argument when empty.
  void at(double t, double* torque_front, double* torque_rear) const;
  double startTime() const { return t_.empty() ? 0.0 : t_.front(); }
  double endTime() const { return t_.empty() ? 0.0 : t_.back(); }
  bool empty() const { return t_.empty(); }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<double> t_, t1_, t2_;
  mutable std::size_t cursor_ = 0;
};

struct ManoeuvreOptions {
  ManoeuvreType type = ManoeuvreType::kSawtooth;
  /// e in (0, 1.2]: target |mu_i| / (lambda mu_peak,i) at the end of each ramp (sawtooth,
  /// braking without torque).
  double excitation = 0.8;
  SawtoothOptions sawtooth;
  BrakingOptions braking;
  ConstantSpeedOptions constant_speed;
  std::string torque_file;   ///< torque_csv: resolved path
  TorqueTable torque_table;  ///< torque_csv: the loaded file

  bool usesExcitation() const;
  /// True if the torques do not depend on the plant state: coast_down, torque_csv and braking
  /// with a fixed torque. sawtooth (shooting, drag compensation), braking to an excitation and
  /// constant_speed are closed-loop (on the true state).
  bool isOpenLoop() const;
  void validate() const;
  /// Keys: type (sawtooth | constant_speed | coast_down | braking | torque_csv) and the keys of
  /// that type only: sawtooth {excitation, segment, wheelie_margin, drag_compensation,
  /// drag_factor, speed_gain, max_compensation, tolerance, max_iterations, start_delay,
  /// ramp_friction (end | lowest)}; braking {excitation,
  /// start, ramp, torque}; constant_speed {speed, gain}; torque_csv {file}.
  static ManoeuvreOptions fromConfig(const ConfigMap& map);
};

/// The torques for one plant step.
struct TorqueCommand {
  double front = 0.0;  ///< T_1, N m
  double rear = 0.0;   ///< T_2, N m
};

enum class SegmentKind { kDrive, kBrake };

/// One ramp of a sawtooth (or the ramp of `braking`) and what it achieved at its end (the last
/// sample inside the segment, where the ramp torque reaches its peak).
struct SegmentResult {
  int index = 0;
  SegmentKind kind = SegmentKind::kDrive;
  int wheel = 2;           ///< excited wheel (2 for drive, 1 for brake)
  double t_start = 0.0;    ///< s, first sample
  double t_end = 0.0;      ///< s, last sample (end of the ramp)
  double requested = 0.0;  ///< e requested
  /// lambda_mux the ramp aimed at over lambda_mux at its end (1, or below 1 for a ramp across an
  /// upward step with RampFriction::kLowest).
  double friction_ratio = 1.0;
  double target_mu = 0.0;       ///< |mu_i| aimed at (after the cap), at the end-of-ramp load
  double achieved_mu = 0.0;     ///< mu_i = F_xi/F_zi at the end of the ramp (signed)
  double tyre_mu_max = 0.0;     ///< lambda mu_peak,i(F_zi) at the end of the ramp
  double excitation = 0.0;      ///< |achieved_mu| / tyre_mu_max (what the shooting controls)
  double excitation_log = 0.0;  ///< max_i |mu_i| / mu_max (the log's mu_max; docs/architecture.md)
  double limit_mu = 0.0;        ///< wheelie (b/h) or stoppie (a/h) limit of the excited wheel
  bool capped = false;          ///< target set by margin * limit instead of e mu_peak
  bool complete = false;        ///< the end of the ramp was reached inside the run
  bool converged = false;       ///< shooting met its tolerance
  double peak_torque = 0.0;     ///< N m, ramp height (without the drag compensation)
  int iterations = 0;           ///< shooting simulations
  double v_start = 0.0, v_end = 0.0;  ///< m/s
};
const char* toString(SegmentKind kind);

/// Computes the torques step by step. `command` is called once per plant step before the step,
/// `observe` with the evaluation at that sample (state and command).
class ManoeuvreController {
 public:
  virtual ~ManoeuvreController() = default;
  virtual TorqueCommand command(const Plant& plant) = 0;
  virtual void observe(const Plant& plant, const TorqueCommand& command,
                       const PlantEvaluation& evaluation) {
    (void)plant;
    (void)command;
    (void)evaluation;
  }
  virtual std::vector<SegmentResult> segments() const { return {}; }
};

/// Builds the controller; v_ref = initial speed. No sawtooth segment starts at or after
/// `end_time` (the run's duration).
std::unique_ptr<ManoeuvreController> makeController(
    const ManoeuvreOptions& options, double initial_speed,
    double end_time = std::numeric_limits<double>::infinity());

}  // namespace motomu
