#pragma once
/// @file plant.hpp
/// The simulation plant: the planar three-DOF motorcycle of motorcycle.hpp with the full Magic
/// Formula per wheel (front tyre on wheel 1, rear tyre on wheel 2, gamma = 0, V_x = |v_x| since
/// the slip already carries the direction, file pressure), the vertical-load algebraic loop solved
/// exactly at every stage, a friction brake that cannot spin a wheel backwards, and RK4
/// integration. See docs/plant.md.

#include <cstdint>
#include <string>
#include <vector>

#include "motomu/simulation/road.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

/// Integration and solver options of the plant.
struct PlantOptions {
  double step = 1e-3;  ///< s, RK4 step h (ZOH period of the torques, finest log period)
  double v_min = 1.0;  ///< m/s, slip denominator floor max(|v_x|, v_min) (docs/architecture.md)
  /// Relative tolerance of the load fixed point: |S - g(S)| <= tol (m g + |S|).
  double load_tolerance = 1e-9;
  int max_load_iterations = 30;  ///< secant iterations before the bisection fallback
  /// RK4 sub-steps are taken so that h_sub <= substep_ratio * tau_slip, with
  /// tau_slip = min_i I_i max(|v_x|, v_min) / (r_i^2 K_x,i) the wheel-slip time constant.
  double substep_ratio = 1.0;
  int max_substeps = 200;
  /// A wheel counts as locked (event) when its brake holds omega_i = 0 above this speed.
  double lock_speed = 0.5;  ///< m/s
  /// Lift-off (F_z1 <= 0 wheelie, F_z2 <= 0 stoppie) always clamps the lifted wheel's load to 0
  /// (no tyre force, the other wheel carries m g) and is reported as an event. true: the
  /// simulation stops at the first lift-off; false: it continues (clamped) and reports the
  /// event's start and end.
  bool stop_on_lift_off = false;
  void validate() const;  ///< throws std::invalid_argument naming the field
};

/// One instantaneous change of the road scaling factor lambda_mux.
struct FrictionStep {
  double t = 0.0;           ///< s, time the new value takes effect
  double lambda_mux = 1.0;  ///< LMUX applied to both tyres from t on
};

/// Piecewise-constant lambda_mux(t): 1 before the first entry, then each entry's value from its
/// time on. A step takes effect at the first plant step t_k >= t (within 1e-9 h).
class FrictionSchedule {
 public:
  FrictionSchedule() = default;
  /// Throws std::invalid_argument unless times are >= 0 and strictly increasing and every
  /// lambda_mux is finite and in (0, 3].
  explicit FrictionSchedule(std::vector<FrictionStep> steps);
  double at(double t) const;
  const std::vector<FrictionStep>& steps() const { return steps_; }

 private:
  std::vector<FrictionStep> steps_;
};

/// One point of a plant tyre's Magic Formula scaling factor over time (tyre warm-up, pressure
/// loss): `factor` (LKX, LCX, LEX, LHX, LVX, LFZO; not LMUX, the road) of `tyre` (front, rear
/// or both) is `value` at time t.
struct TyreScalingPoint {
  double t = 0.0;             ///< s
  std::string tyre = "both";  ///< front | rear | both
  std::string factor = "LKX";
  double value = 1.0;
};

/// Scaling factors of the plant's tyres as functions of time: for each (tyre, factor) the
/// points of that series, linear between them, the first value before the first point and the
/// last after the last one. Applied at the start of every plant step (held over the step).
class TyreScalingSchedule {
 public:
  TyreScalingSchedule() = default;
  /// Throws std::invalid_argument naming the point for an unknown tyre or factor, LMUX, a
  /// value outside [0, 10], or times of one series not strictly increasing.
  explicit TyreScalingSchedule(std::vector<TyreScalingPoint> points);
  bool empty() const { return points_.empty(); }
  const std::vector<TyreScalingPoint>& points() const { return points_; }
  /// Value of `factor` of `tyre` ("front" or "rear") at t, or NaN if no series sets it.
  double at(double t, const std::string& tyre, const std::string& factor) const;
  /// Sets every scheduled factor of the two tyres to its value at t.
  void apply(double t, MfTyre* front, MfTyre* rear) const;

 private:
  std::vector<TyreScalingPoint> points_;
  mutable std::vector<double> applied_;  ///< last value set per point and tyre (front, rear)
};

/// Everything the plant computes at one state and input.
struct PlantEvaluation {
  PlanarForces<double> forces;  ///< kappa_i, F_xi, F_res, a_x = dv_x/dt
  /// Vertical loads from the converged S; a lifted wheel has exactly 0 (and F_x = 0), the
  /// other one m g (the pitch balance cannot hold: the bike rotates, not modelled).
  double fz1 = 0.0, fz2 = 0.0;
  double ground_force = 0.0;  ///< S = F_x1 + F_x2 - F_roll (converged)
  PlantState<double> dx = PlantState<double>::Zero();
  double kx1 = 0.0, kx2 = 0.0;                        ///< MF slip stiffnesses K_xk at the loads, N
  int load_iterations = 0;                            ///< g(S) evaluations used by the fixed point
  bool lift_off_front() const { return fz1 <= 0.0; }  ///< wheelie
  bool lift_off_rear() const { return fz2 <= 0.0; }   ///< stoppie
};

/// Traction coefficient mu = F_x / F_z, 0 for a lifted wheel (F_z = 0 carries no force).
inline double tractionCoefficient(double fx, double fz) { return fz > 0.0 ? fx / fz : 0.0; }

/// What happened during one plant step.
struct StepOutcome {
  bool wheelie = false;             ///< F_z1 <= 0 at some stage of the step
  bool stoppie = false;             ///< F_z2 <= 0 at some stage of the step
  bool locked[2] = {false, false};  ///< wheel held at omega = 0 by its brake after the step
  int substeps = 1;
  int load_iterations = 0;
};

/// The motorcycle plant. Copyable (the sawtooth manoeuvre simulates copies to choose its peaks);
/// not thread-shared.
class Plant {
 public:
  /// Throws std::invalid_argument for invalid bike or options. `road`: the grade the plant
  /// feels (flat by default; the estimators' shared model planarDynamics never sees it).
  Plant(const BikeParameters& bike, const MfTyre& front, const MfTyre& rear,
        const PlantOptions& options = {}, FrictionSchedule friction = {}, RoadProfile road = {});

  /// Time 0, v_x = speed, both wheels free rolling (omega_i = v_x / r_i, kappa = 0).
  void reset(double speed);
  /// Sets an arbitrary state (tests); omega_i < 0 or non-finite values throw.
  void setState(const PlantState<double>& x);

  const PlantState<double>& state() const { return x_; }
  double time() const { return static_cast<double>(k_) * options_.step; }
  std::int64_t stepIndex() const { return k_; }
  double step() const { return options_.step; }
  const BikeParameters& bike() const { return bike_; }
  const PlantOptions& options() const { return options_; }
  const FrictionSchedule& friction() const { return friction_; }
  /// Time-varying tyre scaling factors (empty: the tyres as constructed). Applied from the
  /// current step on.
  void setTyreSchedule(TyreScalingSchedule schedule);
  const TyreScalingSchedule& tyreSchedule() const { return tyre_schedule_; }
  const RoadProfile& road() const { return road_; }
  /// Grade angle theta in effect now (held over the step that starts at time(), like the
  /// torques), rad; 0 on a flat road.
  double grade() const { return grade_; }
  const MfTyre& frontTyre() const { return front_; }  ///< with the current LMUX
  const MfTyre& rearTyre() const { return rear_; }

  /// lambda_mux in effect now (during the step that starts at time()).
  double lambda() const { return lambda_; }
  /// Static loads F_z1 = m g b / p, F_z2 = m g a / p.
  WheelLoads<double> staticLoads() const;
  /// The true friction potential, the reference of every metric (log column `mu_max`):
  ///   mu_max(t) = lambda_mux(t) * (mu_peak,1(F_z1,static) + mu_peak,2(F_z2,static)) / 2
  /// with mu_peak,i the MF peak mu_x = D_x/F_z of tyre i at lambda = 1 (peakFriction).
  double muMax() const { return lambda_ * mu_reference_; }
  double muReference() const { return mu_reference_; }  ///< mu_max at lambda = 1
  /// Current true peak mu_x of one tyre (1 = front, 2 = rear) at load fz, incl. lambda.
  double tyrePeakFriction(int wheel, double fz) const;

  /// Forces at the current state for the torques (solves the load fixed point).
  PlantEvaluation evaluate(double torque_front, double torque_rear) const;
  PlantEvaluation evaluate(const PlantState<double>& x, double torque_front,
                           double torque_rear) const;

  /// Advances by one step h with the torques held (ZOH). Brake projection: a wheel whose speed
  /// would become negative under a braking (negative) torque is locked, omega_i = 0. Throws
  /// std::invalid_argument for non-finite torques. `start` may pass the evaluation at the
  /// current state for these torques (saves one stage).
  StepOutcome advance(double torque_front, double torque_rear,
                      const PlantEvaluation* start = nullptr);

 private:
  PlantEvaluation evaluateWithGuess(const PlantState<double>& x, double t1, double t2,
                                    double guess) const;
  double fxFront(double fz, double kappa, double vx, double* kx) const;
  double fxRear(double fz, double kappa, double vx, double* kx) const;
  void syncFriction();
  void syncRoad();
  void syncTyres();
  int substepsFor(const PlantEvaluation& e) const;

  BikeParameters bike_;
  MfTyre front_, rear_;
  PlantOptions options_;
  FrictionSchedule friction_;
  TyreScalingSchedule tyre_schedule_;
  RoadProfile road_;
  double grade_ = 0.0, sin_grade_ = 0.0, cos_grade_ = 1.0;  ///< theta of the current step
  PlantState<double> x_ = PlantState<double>::Zero();
  std::int64_t k_ = 0;
  double lambda_ = 1.0;
  double mu_reference_ = 1.0;
  double rolling_force_ = 0.0;    ///< f_r m g
  mutable double s_guess_ = 0.0;  ///< warm start of the fixed point
  mutable double s_slope_ = 0.0;  ///< last estimate of g'(S)
};

}  // namespace motomu
