/// @file plant.cpp
/// Plant of plant.hpp: full-MF planar motorcycle, exact load fixed point, RK4, brake
/// projection. Equations and measured limits: docs/plant.md.
#include "motomu/simulation/plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "motomu/core/integration.hpp"

namespace motomu {

namespace {
void require(bool ok, const std::string& field, const std::string& expectation, double value) {
  if (!ok) {
    std::ostringstream msg;
    msg << field << ": expected " << expectation << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

void PlantOptions::validate() const {
  require(std::isfinite(step) && step >= 1e-6 && step <= 0.05, "step", "1e-6 <= h <= 0.05 s", step);
  require(std::isfinite(v_min) && v_min >= 0.01 && v_min <= 10, "v_min", "0.01 <= v_min <= 10 m/s",
          v_min);
  require(std::isfinite(load_tolerance) && load_tolerance >= 1e-15 && load_tolerance <= 1e-3,
          "load_tolerance", "1e-15 <= tol <= 1e-3", load_tolerance);
  require(max_load_iterations >= 2 && max_load_iterations <= 1000, "max_load_iterations", "2..1000",
          max_load_iterations);
  require(std::isfinite(substep_ratio) && substep_ratio > 0 && substep_ratio <= 2.5,
          "substep_ratio", "0 < ratio <= 2.5 (RK4 is unstable beyond h/tau = 2.78)", substep_ratio);
  require(max_substeps >= 1 && max_substeps <= 100000, "max_substeps", "1..100000", max_substeps);
  require(std::isfinite(lock_speed) && lock_speed >= 0, "lock_speed", "a speed >= 0 m/s",
          lock_speed);
}

FrictionSchedule::FrictionSchedule(std::vector<FrictionStep> steps) : steps_(std::move(steps)) {
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const std::string where = "friction[" + std::to_string(i) + "]";
    require(std::isfinite(steps_[i].t) && steps_[i].t >= 0, where + ".t", "a time >= 0 s",
            steps_[i].t);
    if (i > 0) {
      require(steps_[i].t > steps_[i - 1].t, where + ".t",
              "a time after the previous entry's (strictly increasing)", steps_[i].t);
    }
    require(std::isfinite(steps_[i].lambda_mux) && steps_[i].lambda_mux > 0 &&
                steps_[i].lambda_mux <= 3,
            where + ".lambda_mux", "0 < lambda_mux <= 3", steps_[i].lambda_mux);
  }
}

double FrictionSchedule::at(double t) const {
  double lambda = 1.0;
  for (const auto& s : steps_) {
    if (s.t <= t) lambda = s.lambda_mux;
  }
  return lambda;
}

TyreScalingSchedule::TyreScalingSchedule(std::vector<TyreScalingPoint> points)
    : points_(std::move(points)) {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    TyreScalingPoint& p = points_[i];
    const std::string where = "tyre_schedule[" + std::to_string(i) + "]";
    for (char& c : p.factor) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (p.tyre != "front" && p.tyre != "rear" && p.tyre != "both") {
      throw std::invalid_argument(where + ".tyre: expected front, rear or both, got '" + p.tyre +
                                  "'");
    }
    static const char* const kFactors[] = {"LKX", "LCX", "LEX", "LHX", "LVX", "LFZO"};
    if (std::find(std::begin(kFactors), std::end(kFactors), p.factor) == std::end(kFactors)) {
      throw std::invalid_argument(where + ": factor '" + p.factor +
                                  "' cannot be scheduled (LKX, LCX, LEX, LHX, LVX, LFZO; LMUX "
                                  "is the road: friction)");
    }
    require(std::isfinite(p.t) && p.t >= 0.0, where + ".t", "t >= 0", p.t);
    require(std::isfinite(p.value) && p.value >= 0.0 && p.value <= 10.0, where + "." + p.factor,
            "0 <= value <= 10", p.value);
    for (std::size_t j = 0; j < i; ++j) {
      const TyreScalingPoint& q = points_[j];
      if (q.factor == p.factor && (q.tyre == p.tyre || q.tyre == "both" || p.tyre == "both") &&
          !(p.t > q.t)) {
        throw std::invalid_argument(where + ".t: the points of " + p.tyre + " " + p.factor +
                                    " must be in strictly increasing time order");
      }
    }
  }
}

double TyreScalingSchedule::at(double t, const std::string& tyre, const std::string& factor) const {
  const TyreScalingPoint* prev = nullptr;
  for (const TyreScalingPoint& p : points_) {
    if (p.factor != factor || (p.tyre != tyre && p.tyre != "both")) continue;
    if (p.t >= t) {
      if (!prev) return p.value;
      const double w = (t - prev->t) / (p.t - prev->t);
      return prev->value + w * (p.value - prev->value);
    }
    prev = &p;
  }
  return prev ? prev->value : std::numeric_limits<double>::quiet_NaN();
}

void TyreScalingSchedule::apply(double t, MfTyre* front, MfTyre* rear) const {
  // setScaling checks the MF for finiteness: only a changed value is set.
  applied_.resize(2 * points_.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const TyreScalingPoint& p = points_[i];
    for (int w = 0; w < 2; ++w) {
      if (p.tyre == (w == 0 ? "rear" : "front")) continue;
      const double v = at(t, w == 0 ? "front" : "rear", p.factor);
      if (v == applied_[2 * i + w]) continue;
      (w == 0 ? front : rear)->setScaling(p.factor, v);
      applied_[2 * i + w] = v;
    }
  }
}

void Plant::setTyreSchedule(TyreScalingSchedule schedule) {
  tyre_schedule_ = std::move(schedule);
  syncTyres();
}

void Plant::syncTyres() {
  if (!tyre_schedule_.empty()) tyre_schedule_.apply(time(), &front_, &rear_);
}

Plant::Plant(const BikeParameters& bike, const MfTyre& front, const MfTyre& rear,
             const PlantOptions& options, FrictionSchedule friction, RoadProfile road)
    : bike_(bike),
      front_(front),
      rear_(rear),
      options_(options),
      friction_(std::move(friction)),
      road_(std::move(road)) {
  bike_.validate();
  options_.validate();
  // The reference mu_max uses the tyres at lambda = 1 whatever LMUX their files carry.
  const WheelLoads<double> w = staticLoads();
  mu_reference_ = referenceFriction(front_, rear_, w.front, w.rear);
  rolling_force_ = bike_.rolling_resistance * bike_.mass * bike_.gravity;
  reset(0.0);
}

WheelLoads<double> Plant::staticLoads() const { return loadsFromGroundForce(bike_, 0.0); }

void Plant::syncFriction() {
  // A step at t_s takes effect at the first grid time t_k >= t_s (1e-9 h tolerance).
  const double lambda = friction_.at(time() + 1e-9 * options_.step);
  if (lambda != lambda_) {
    lambda_ = lambda;
    front_.setScaling("LMUX", lambda);
    rear_.setScaling("LMUX", lambda);
  }
}

void Plant::syncRoad() {
  // Held over the step, like the torques (ZOH at the step's start time).
  if (road_.flat()) return;
  grade_ = road_.angleAt(time());
  sin_grade_ = std::sin(grade_);
  cos_grade_ = std::cos(grade_);
}

void Plant::reset(double speed) {
  if (!std::isfinite(speed) || speed < 0) {
    throw std::invalid_argument("plant reset: expected a finite speed >= 0, got " +
                                std::to_string(speed));
  }
  k_ = 0;
  x_(kVx) = speed;
  x_(kOmega1) = speed / bike_.radius_front;
  x_(kOmega2) = speed / bike_.radius_rear;
  lambda_ = std::numeric_limits<double>::quiet_NaN();  // force the LMUX update
  syncFriction();
  syncRoad();
  syncTyres();
  s_guess_ = 0.0;
  s_slope_ = 0.0;
}

void Plant::setState(const PlantState<double>& x) {
  for (int i = 0; i < kPlantStates; ++i) {
    if (!std::isfinite(x(i))) throw std::invalid_argument("plant state: non-finite value");
  }
  if (x(kOmega1) < 0 || x(kOmega2) < 0) {
    throw std::invalid_argument("plant state: wheel speeds must be >= 0");
  }
  x_ = x;
}

double Plant::tyrePeakFriction(int wheel, double fz) const {
  return peakFriction(wheel == 1 ? front_ : rear_, fz);
}

// The MF is evaluated at V_x = |v_x|: the plant's slip kappa = -(v_x - omega r)/max(|v_x|,
// v_min) already has the sign of the sliding for either direction of travel, so F_x0(kappa)
// opposes the slip velocity as it is. The MF's sign flip for V_x < 0 belongs to a slip
// defined with the signed speed; applied here it would push a bike sliding backwards on a
// locked wheel further backwards (test PlantFuzz.TyreForceOpposesTheSlipVelocity...).
double Plant::fxFront(double fz, double kappa, double vx, double* kx) const {
  if (!(fz > 0.0)) {  // lifted wheel: no contact force (and no MF call at F_z <= 0)
    *kx = 0.0;
    return 0.0;
  }
  const auto f = pureLongitudinalForce<double>(front_, fz, kappa, 0.0, std::abs(vx), 0.0);
  *kx = f.kxk;
  return f.fx;
}

double Plant::fxRear(double fz, double kappa, double vx, double* kx) const {
  if (!(fz > 0.0)) {
    *kx = 0.0;
    return 0.0;
  }
  const auto f = pureLongitudinalForce<double>(rear_, fz, kappa, 0.0, std::abs(vx), 0.0);
  *kx = f.kxk;
  return f.fx;
}

PlantEvaluation Plant::evaluate(double torque_front, double torque_rear) const {
  return evaluateWithGuess(x_, torque_front, torque_rear, s_guess_);
}

PlantEvaluation Plant::evaluate(const PlantState<double>& x, double torque_front,
                                double torque_rear) const {
  return evaluateWithGuess(x, torque_front, torque_rear, s_guess_);
}

/// Solves the vertical-load loop exactly. With the slips fixed by the state,
///   S = g(S) = F_x1(F_z1(S), kappa_1) + F_x2(F_z2(S), kappa_2) - F_roll,
///   F_z1 = (m g b - S h)/p,  F_z2 = (m g a + S h)/p     (loadsFromGroundForce)
/// is a scalar fixed point; secant iteration on r(S) = S - g(S) from the previous solution,
/// converged when |r| <= tol (m g + |S|); bisection on [-10 m g, 10 m g] as a fallback.
/// A load that would be <= 0 is clamped to 0 (lift-off), the other wheel then carries m g.
/// On a grade theta the road carries m g cos(theta) and gravity pulls along it (at the c.g.,
/// no pitch moment):
///   F_z1 = (m g cos(theta) b - S h)/p,  F_z2 = (m g cos(theta) a + S h)/p,
///   F_roll = f_r m g cos(theta),  dv_x/dt = (F_x1 + F_x2 - F_res)/m - g sin(theta).
/// A flat road takes the code path without these factors (bit-identical to no road).
namespace {
/// The last two iterates of solveFixedPoint and their residuals r = S - g(S).
struct FixedPoint {
  double s = 0.0, r = 0.0;                    ///< the answer and its residual
  double s_previous = 0.0, r_previous = 0.0;  ///< the iterate before (for the next slope)
};

/// Solves S = g(S) (the ground force of the load balance) for r(S) = S - g(S) = 0, converged
/// when |r| <= tolerance(S): from `guess` S_0 one Newton step with the known slope g'
/// (S_1 = S_0 - r_0 / (1 - slope); slope 0 = a plain fixed-point step), then secant steps
///   S_{k+1} = S_k - r_k (S_k - S_{k-1}) / (r_k - r_{k-1})   (S_k - r_k if that is not finite)
/// up to `max_iterations`, then bisection on [-bracket, bracket] (r continuous, r(-bracket) < 0 <
/// r(bracket) since |g| is bounded by the tyres' peak forces), at most 200 halvings.
template <class G, class Tolerance>
FixedPoint solveFixedPoint(G& g, const Tolerance& tolerance, double guess, double slope,
                           int max_iterations, double bracket) {
  double s0 = guess;
  double r0 = s0 - g(s0);
  double s = s0, r = r0;
  bool converged = std::abs(r0) <= tolerance(s0);
  if (!converged) {
    s = s0 - r0 / (1.0 - slope);
    r = s - g(s);
    for (int it = 0; it < max_iterations; ++it) {
      if (std::abs(r) <= tolerance(s)) {
        converged = true;
        break;
      }
      const double denom = r - r0;
      double next = (denom != 0.0 && std::isfinite(denom)) ? s - r * (s - s0) / denom : s - r;
      if (!std::isfinite(next)) next = s - r;
      s0 = s;
      r0 = r;
      s = next;
      r = s - g(s);
    }
  }
  if (!converged) {
    double lo = -bracket, hi = bracket;
    for (int it = 0; it < 200; ++it) {
      s = 0.5 * (lo + hi);
      r = s - g(s);
      if (std::abs(r) <= tolerance(s)) break;
      if (r > 0) {
        hi = s;
      } else {
        lo = s;
      }
    }
  }
  return {s, r, s0, r0};
}

}  // namespace

PlantEvaluation Plant::evaluateWithGuess(const PlantState<double>& x, double t1, double t2,
                                         double guess) const {
  const double v_min = options_.v_min;
  const double kappa1 = longitudinalSlip(x(kOmega1), bike_.radius_front, x(kVx), v_min);
  const double kappa2 = longitudinalSlip(x(kOmega2), bike_.radius_rear, x(kVx), v_min);
  const bool graded = !road_.flat();
  double roll = rolling_force_ * smoothSign(x(kVx), 0.1);  // as in resistiveForce
  double mg = bike_.mass * bike_.gravity;
  if (graded) {
    roll *= cos_grade_;
    mg *= cos_grade_;
  }

  double fx1 = 0, fx2 = 0, kx1 = 0, kx2 = 0;
  int evaluations = 0;
  // Loads of S, a lifted wheel clamped to 0 (vertical balance F_z1 + F_z2 = m g kept).
  auto loads = [&](double s) {
    WheelLoads<double> w;
    if (graded) {
      const double p = bike_.wheelbase;
      w = {(mg * bike_.cg_to_rear - s * bike_.cg_height) / p,
           (mg * bike_.cgToFront() + s * bike_.cg_height) / p};
    } else {
      w = loadsFromGroundForce(bike_, s);
    }
    if (w.front <= 0.0) {
      w.front = 0.0;
      w.rear = mg;
    } else if (w.rear <= 0.0) {
      w.rear = 0.0;
      w.front = mg;
    }
    return w;
  };
  // g(S); leaves the forces at loads(S) in fx1, fx2.
  auto g = [&](double s) {
    const WheelLoads<double> w = loads(s);
    fx1 = fxFront(w.front, kappa1, x(kVx), &kx1);
    fx2 = fxRear(w.rear, kappa2, x(kVx), &kx2);
    ++evaluations;
    return fx1 + fx2 - roll;
  };
  auto tolerance = [&](double s) { return options_.load_tolerance * (mg + std::abs(s)); };

  const double slope = std::isfinite(s_slope_) && s_slope_ < 0.95 ? s_slope_ : 0.0;
  const FixedPoint root = solveFixedPoint(g, tolerance, std::isfinite(guess) ? guess : 0.0, slope,
                                          options_.max_load_iterations, 10.0 * mg);
  const double s = root.s;
  s_guess_ = s;
  // Secant slope of r between the last two iterates: r' = 1 - g'.
  if (evaluations >= 2 && s != root.s_previous && std::isfinite(root.r - root.r_previous)) {
    const double dr = (root.r - root.r_previous) / (s - root.s_previous);
    if (std::isfinite(dr)) s_slope_ = 1.0 - dr;
  }

  PlantEvaluation e;
  const WheelLoads<double> w = loads(s);
  e.fz1 = w.front;
  e.fz2 = w.rear;
  e.ground_force = s;
  e.kx1 = kx1;
  e.kx2 = kx2;
  e.load_iterations = evaluations;
  // The forces of the last g evaluation belong to the converged loads: planarDynamics gets them
  // through the tyre callbacks, so its slips and derivatives are the ones solved above.
  const double f1 = fx1, f2 = fx2;
  e.dx = planarDynamics<double>(
      bike_, x, t1, t2, e.fz1, e.fz2, [f1](double, double) { return f1; },
      [f2](double, double) { return f2; }, v_min, &e.forces);
  if (graded) {
    // planarDynamics includes rolling resistance at m g: replace it by the graded one, add the
    // gravity component along the road.
    const double flat_roll = rolling_force_ * smoothSign(x(kVx), 0.1);
    e.dx(kVx) += (flat_roll - roll) / bike_.mass - bike_.gravity * sin_grade_;
    e.forces.resistance += roll - flat_roll;
    e.forces.ax = e.dx(kVx);
  }
  return e;
}

int Plant::substepsFor(const PlantEvaluation& e) const {
  // The estimators' sub-step rule (integration.hpp) on the faster wheel-slip mode,
  // lambda_i = r_i^2 K_x,i / (I_i max(|v_x|, v_min)), with the plant's own ratio and cap.
  const double lambda = std::max(
      slipModeRate(e.kx1, bike_.radius_front, bike_.inertia_front, x_(kVx), options_.v_min),
      slipModeRate(e.kx2, bike_.radius_rear, bike_.inertia_rear, x_(kVx), options_.v_min));
  return rk4Substeps(options_.step, lambda, options_.substep_ratio, options_.max_substeps);
}

StepOutcome Plant::advance(double torque_front, double torque_rear, const PlantEvaluation* start) {
  if (!std::isfinite(torque_front) || !std::isfinite(torque_rear)) {
    std::ostringstream msg;
    msg << "plant: non-finite torque (T1 = " << torque_front << ", T2 = " << torque_rear
        << ") at t = " << time();
    throw std::invalid_argument(msg.str());
  }
  StepOutcome out;
  const PlantEvaluation e0 = start ? *start : evaluate(torque_front, torque_rear);
  out.substeps = substepsFor(e0);
  const double hs = options_.step / out.substeps;
  const double torque[2] = {torque_front, torque_rear};
  PlantState<double> x = x_;
  // Friction-brake projection: a braking (negative) torque cannot spin a wheel backwards, so
  // a stage or step state with omega_i < 0 under T_i < 0 is projected onto omega_i = 0 (locked).
  auto project = [&](PlantState<double>& xs) {
    if (torque_front < 0.0 && xs(kOmega1) < 0.0) xs(kOmega1) = 0.0;
    if (torque_rear < 0.0 && xs(kOmega2) < 0.0) xs(kOmega2) = 0.0;
  };
  auto stage = [&](PlantState<double> xs) {
    project(xs);
    const PlantEvaluation e = evaluate(xs, torque_front, torque_rear);
    out.wheelie = out.wheelie || e.lift_off_front();
    out.stoppie = out.stoppie || e.lift_off_rear();
    out.load_iterations += e.load_iterations;
    return e.dx;
  };
  out.wheelie = e0.lift_off_front();
  out.stoppie = e0.lift_off_rear();
  for (int i = 0; i < out.substeps; ++i) {
    // Classical RK4 with the torques held over the step, projected after every sub-step.
    x = rungeKutta4(stage, x, hs, 1, i == 0 ? &e0.dx : nullptr);
    project(x);
  }
  for (int w = 0; w < 2; ++w) {
    const int idx = w == 0 ? kOmega1 : kOmega2;
    out.locked[w] = x(idx) == 0.0 && torque[w] < 0.0;
  }
  x_ = x;
  ++k_;
  syncFriction();
  syncRoad();
  syncTyres();
  return out;
}

}  // namespace motomu
