#pragma once
/// @file motorcycle.hpp
/// Planar three-DOF motorcycle (Klinger et al., Fig. 2): states v_x, omega_1, omega_2.
///   m dv_x/dt      = F_x1 + F_x2 - F_res(v_x)
///   I_i domega_i/dt = T_i - r_i F_xi
/// Index 1 = front, 2 = rear. Quasi-static vertical loads from the c.g. coordinates:
/// a = horizontal distance c.g. - front contact, b = c.g. - rear contact, h = c.g. height,
/// p = a + b the wheelbase. Drag acts at the c.g. height (no pitch moment), rolling resistance
/// and tyre forces at the ground.

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace motomu {

/// Named indices of the plant state.
enum PlantIndex { kVx = 0, kOmega1 = 1, kOmega2 = 2, kPlantStates = 3 };

template <class T>
using PlantState = Eigen::Matrix<T, kPlantStates, 1>;

struct BikeParameters {
  std::string name = "sport-tourer";
  double mass = 270.0;                ///< kg, bike + rider
  double wheelbase = 1.448;           ///< m, p
  double cg_to_rear = 0.688;          ///< m, b (horizontal, from the rear contact point)
  double cg_height = 0.640;           ///< m, h
  double inertia_front = 0.600;       ///< kg m^2, spin inertia I_1
  double inertia_rear = 0.800;        ///< kg m^2, spin inertia I_2
  double radius_front = 0.294;        ///< m, r_1 (rolling radius used for slip and torque)
  double radius_rear = 0.299;         ///< m, r_2
  double drag_area = 0.467;           ///< m^2, C_d A (Cossalter, sport tourer)
  double air_density = 1.2;           ///< kg/m^3
  double rolling_resistance = 0.015;  ///< -, f_r
  double gravity = 9.81;              ///< m/s^2

  double cgToFront() const { return wheelbase - cg_to_rear; }  ///< a
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
  /// Reads a bike YAML file (keys as the field names); strict: unknown keys are errors.
  static BikeParameters fromYamlFile(const std::string& path);
};

/// Smooth sign used where a kink would break derivatives: v / sqrt(v^2 + eps^2).
template <class T>
T smoothSign(const T& v, double eps) {
  using std::sqrt;
  return v / sqrt(v * v + T(eps * eps));
}

/// Resistive force F_res = 0.5 rho C_d A v|v| + f_r m g sgn_eps(v), with sgn_eps smooth
/// (eps = 0.1 m/s) so it vanishes at standstill.
template <class T>
T resistiveForce(const BikeParameters& bike, const T& vx) {
  using std::abs;
  return T(0.5 * bike.air_density * bike.drag_area) * vx * abs(vx) +
         T(bike.rolling_resistance * bike.mass * bike.gravity) * smoothSign(vx, 0.1);
}

template <class T>
struct WheelLoads {
  T front;  ///< F_z1
  T rear;   ///< F_z2
};

/// Quasi-static load transfer from the longitudinal acceleration (the paper's estimator form):
///   F_z1 = m (g b - a_x h) / p,   F_z2 = m (g a + a_x h) / p.
template <class T>
WheelLoads<T> loadsFromAcceleration(const BikeParameters& bike, const T& ax) {
  const double p = bike.wheelbase, m = bike.mass, g = bike.gravity;
  return {T(m / p) * (T(g * bike.cg_to_rear) - ax * T(bike.cg_height)),
          T(m / p) * (T(g * bike.cgToFront()) + ax * T(bike.cg_height))};
}

/// Loads from the total ground longitudinal force S = F_x1 + F_x2 - F_roll (pitch balance):
///   F_z1 = (m g b - S h) / p,   F_z2 = (m g a + S h) / p.
template <class T>
WheelLoads<T> loadsFromGroundForce(const BikeParameters& bike, const T& ground_force) {
  const double p = bike.wheelbase, mg = bike.mass * bike.gravity;
  return {(T(mg * bike.cg_to_rear) - ground_force * T(bike.cg_height)) / T(p),
          (T(mg * bike.cgToFront()) + ground_force * T(bike.cg_height)) / T(p)};
}

/// Longitudinal slip kappa = (omega r - v_x) / max(|v_x|, v_min) (docs/architecture.md). Below
/// v_min the denominator is frozen at v_min, so standstill and a locked wheel (omega = 0) give
/// finite slip: kappa = -v_x / max(|v_x|, v_min), i.e. -1 when locked above v_min.
template <class T, class R>
T longitudinalSlip(const T& omega, const R& radius, const T& vx, double v_min) {
  using std::abs;
  const T speed = abs(vx);
  const T denom = speed > T(v_min) ? speed : T(v_min);
  return (omega * T(radius) - vx) / denom;
}

/// Rolling radii of the two wheels (m), scalar-typed for a model that estimates one of them.
template <class T>
struct WheelRadii {
  T front, rear;
};

/// Forces and kinematics behind one evaluation of the planar dynamics.
template <class T>
struct PlanarForces {
  T kappa1, kappa2;  ///< slips
  T fx1, fx2;        ///< tyre forces, N
  T resistance;      ///< F_res, N
  T ax;              ///< dv_x/dt, m/s^2
};

/// Time derivative of the plant state for given torques, loads and rolling radii:
///   m dv_x/dt = F_x1 + F_x2 - F_res(v_x),   I_i domega_i/dt = T_i - r_i F_xi,   kappa_i = (omega_i r_i - v_x) / max(|v_x|, v_min).
/// `fx1(fz, kappa)` and `fx2(fz, kappa)` return the tyre forces (full MF in the plant,
/// simplified MF in estimators).
template <class T, class FxFront, class FxRear>
PlantState<T> planarDynamics(const BikeParameters& bike, const WheelRadii<T>& radii,
                             const PlantState<T>& x, const T& torque_front, const T& torque_rear,
                             const T& fz1, const T& fz2, const FxFront& fx1_fn,
                             const FxRear& fx2_fn, double v_min,
                             PlanarForces<T>* forces = nullptr) {
  const T kappa1 = longitudinalSlip(x(kOmega1), radii.front, x(kVx), v_min);
  const T kappa2 = longitudinalSlip(x(kOmega2), radii.rear, x(kVx), v_min);
  const T fx1 = fx1_fn(fz1, kappa1);
  const T fx2 = fx2_fn(fz2, kappa2);
  const T res = resistiveForce(bike, x(kVx));
  PlantState<T> dx;
  dx(kVx) = (fx1 + fx2 - res) / T(bike.mass);
  dx(kOmega1) = (torque_front - radii.front * fx1) / T(bike.inertia_front);
  dx(kOmega2) = (torque_rear - radii.rear * fx2) / T(bike.inertia_rear);
  if (forces) *forces = {kappa1, kappa2, fx1, fx2, res, dx(kVx)};
  return dx;
}

/// planarDynamics with the bike file's rolling radii.
template <class T, class FxFront, class FxRear>
PlantState<T> planarDynamics(const BikeParameters& bike, const PlantState<T>& x,
                             const T& torque_front, const T& torque_rear, const T& fz1,
                             const T& fz2, const FxFront& fx1_fn, const FxRear& fx2_fn,
                             double v_min, PlanarForces<T>* forces = nullptr) {
  return planarDynamics<T>(bike, WheelRadii<T>{T(bike.radius_front), T(bike.radius_rear)}, x,
                           torque_front, torque_rear, fz1, fz2, fx1_fn, fx2_fn, v_min, forces);
}

}  // namespace motomu
