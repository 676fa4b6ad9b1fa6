#pragma once
/// @file friction_model.hpp
/// The estimators' discrete friction model, written once for the EKFs (ekf/) and the MHE
/// (mhe/): state and parameter layout, load policy, tyres with their slip stiffness frozen at
/// the loads, the continuous right-hand side, the measurements, the slip-mode sub-step rule and
/// the RK4 step. Scalar-templated (double, AdScalar<N>, second-order jets). No YAML here.
///
/// Continuous model (Klinger et al., Fig. 2; planarDynamics of motorcycle.hpp):
///   m dv_x/dt       = F_x1 + F_x2 - F_res(v_x),     I_i domega_i/dt = T_i - r_i F_xi,
///   F_xi = F_x(F_zi, kappa_i, mu_max, k_i)   (simplified MF, one mu_max for both tyres, the
///                                            presumed slip stiffness scaled: K_x -> k_i K_x),
///   dtheta/dt = 0                        (theta = [mu_max, k_1, k_2, b, gamma, rho, c_1, c_2];
///                                         random walks and bounds are the estimators').
/// Sensor and road errors (nominal b = gamma = 0, rho = c_i = 1): the rear radius is rho r_2,
/// the wheel torques c_i T_i, and the road grade takes gamma = g sin(grade) from dv_x/dt:
///   m dv_x/dt = F_x1 + F_x2 - F_res(v_x) - m gamma,   I_i domega_i/dt = c_i T_i - r_i F_xi.
/// Measurements y = [a_x, omega_1, omega_2] with a_x = dv_x/dt + gamma + b (the specific force
/// plus the accelerometer offset).
/// Loads F_zi are inputs held over an interval (load policy below), the torques T_i too.
/// Discrete model: classic RK4 over the interval in n sub-steps, n from the fast slip mode
/// (integration.hpp).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "motomu/core/autodiff.hpp"
#include "motomu/core/integration.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/friction_model_settings.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

/// Named entries of the model parameter vector theta (constant in the model; an estimator
/// gives them a random walk or holds them over a window).
namespace theta {
enum Index : int {
  kMu = 0,  ///< mu_max, the friction potential of both tyres
  kStiffnessFront =
      1,  ///< k_1, scale of the front tyre's presumed slip stiffness K_x (1: as presumed)
  kStiffnessRear = 2,     ///< k_2, scale of the rear tyre's presumed slip stiffness
  kAxOffset = 3,          ///< b, accelerometer offset (m/s^2): a_x = dv_x/dt + gamma + b
  kGrade = 4,             ///< gamma = g sin(road grade) (m/s^2): dv_x/dt loses gamma
  kRadiusScale = 5,       ///< rho, rear rolling radius r_2 -> rho r_2 (front as presumed)
  kTorqueScaleFront = 6,  ///< c_1: the front wheel torque is c_1 T_1 (T_1 as logged)
  kTorqueScaleRear = 7,   ///< c_2: the rear wheel torque is c_2 T_2
  kCount = 8
};
/// Number of sensor and road error entries (b, gamma, rho, c_1, c_2) from kAxOffset on.
constexpr int kErrorCount = kCount - kAxOffset;
}  // namespace theta

template <class T>
using ModelParameters = Eigen::Matrix<T, theta::kCount, 1>;

/// theta = [mu_max, k_1, k_2, b, gamma, rho, c_1, c_2] with the sensor and road errors at their
/// nominal values (b = gamma = 0, rho = c_i = 1) and the stiffness scales default 1 (the tyre
/// as presumed).
template <class T>
ModelParameters<T> modelParameters(const T& mu, const T& k_front = T(1.0),
                                   const T& k_rear = T(1.0)) {
  ModelParameters<T> th;
  th(theta::kMu) = mu;
  th(theta::kStiffnessFront) = k_front;
  th(theta::kStiffnessRear) = k_rear;
  th(theta::kAxOffset) = T(0.0);
  th(theta::kGrade) = T(0.0);
  th(theta::kRadiusScale) = T(1.0);
  th(theta::kTorqueScaleFront) = T(1.0);
  th(theta::kTorqueScaleRear) = T(1.0);
  return th;
}

/// The nominal value of sensor and road error i (0 .. theta::kErrorCount - 1): 0 for the
/// offsets, 1 for the scales.
inline double nominalError(int i) {
  return theta::kAxOffset + i >= theta::kRadiusScale ? 1.0 : 0.0;
}

/// Layout of the augmented state [v_x, omega_1, omega_2, mu_max, (stiffness coordinates)] of
/// an estimator that carries mu_max (and the stiffness scales) in its state (joint EKF).
namespace augmented {
enum Index : int {
  kVx = motomu::kVx,
  kOmega1 = motomu::kOmega1,
  kOmega2 = motomu::kOmega2,
  kMu = kPlantStates,             ///< mu_max
  kStiffness = kPlantStates + 1,  ///< first stiffness coordinate (none, one shared, or k_1, k_2)
};
}  // namespace augmented

/// Layout of the measurement vector y.
namespace measurement {
enum Index : int { kAx = 0, kOmega1 = 1, kOmega2 = 2, kN = 3 };
}  // namespace measurement

template <class T>
using ModelMeasurement = Eigen::Matrix<T, measurement::kN, 1>;

/// A wheel (index 1 = front, 2 = rear).
enum class Wheel { kFront = 0, kRear = 1 };

/// Which tyre forces the model computes; the other wheel is free rolling (F_x = 0, the paper's
/// single-wheel structures).
enum class ActiveTyres { kBoth, kFrontOnly, kRearOnly };

/// The torques held over an interval (zero-order hold).
struct WheelTorques {
  double front = 0.0;  ///< T_1, N m (< 0 braking)
  double rear = 0.0;   ///< T_2, N m
};

/// `tyre` with its slip stiffness at the load fz frozen into the proportional law
/// K = F_z k1 LKX, k1 = K_x(fz) / (fz LKX): F_x(fz, kappa, mu) is unchanged at this load and
/// no exp() of the load law is evaluated per call (F_z is an input, not a state).
inline SimplifiedMf frozenAtLoad(const SimplifiedMf& tyre, double fz) {
  SimplifiedMf t = tyre;
  const double kx = tyre.slipStiffness(fz);
  t.stiffness_law = SlipStiffnessLaw::kProportional;
  t.kx1 = fz > 0.0 && t.lkx != 0.0 ? kx / (fz * t.lkx) : 0.0;
  return t;
}

/// The loads of an interval and the tyres frozen at them.
struct OperatingPoint {
  WheelLoads<double> fz{0.0, 0.0};  ///< N
  SimplifiedMf front, rear;         ///< frozenAtLoad(estimator tyre, fz)
};

/// The estimators' discrete friction model on an EstimatorModel (bike, simplified MF tyres).
class FrictionModel {
 public:
  FrictionModel(const EstimatorModel& model, const FrictionModelSettings& settings)
      : model_(model), settings_(settings) {}

  const EstimatorModel& estimatorModel() const { return model_; }
  const BikeParameters& bike() const { return model_.bike; }
  const FrictionModelSettings& settings() const { return settings_; }
  double vMin() const { return model_.v_min; }
  double radius(Wheel w) const {
    return w == Wheel::kFront ? model_.bike.radius_front : model_.bike.radius_rear;
  }
  double inertia(Wheel w) const {
    return w == Wheel::kFront ? model_.bike.inertia_front : model_.bike.inertia_rear;
  }

  /// Load policy: the quasi-static loads at the measured acceleration ax (and speed vx for
  /// the ground-force law), each clamped to [f, m g - f] with f = load_floor m g (lift-off is
  /// not modelled).
  WheelLoads<double> loads(double ax, double vx) const {
    const BikeParameters& b = model_.bike;
    WheelLoads<double> fz;
    if (settings_.loads == LoadLaw::kGroundForce) {
      // S = F_x1 + F_x2 - F_roll = m a_x + 1/2 rho C_d A v|v|
      const double aero = 0.5 * b.air_density * b.drag_area * vx * std::abs(vx);
      fz = loadsFromGroundForce(b, b.mass * ax + aero);
    } else {
      fz = loadsFromAcceleration(b, ax);
    }
    const double floor = settings_.load_floor * b.mass * b.gravity;
    const double total = b.mass * b.gravity;
    fz.front = std::clamp(fz.front, floor, total - floor);
    fz.rear = std::clamp(fz.rear, floor, total - floor);
    return fz;
  }

  /// The tyres frozen at the loads fz.
  OperatingPoint operatingPoint(const WheelLoads<double>& fz) const {
    return {fz, frozenAtLoad(model_.front, fz.front), frozenAtLoad(model_.rear, fz.rear)};
  }
  /// Loads by the load policy and the tyres frozen at them.
  OperatingPoint operatingPoint(double ax, double vx) const {
    return operatingPoint(loads(ax, vx));
  }

  /// Slip-mode rate lambda_i (integration.hpp) of wheel w at speed vx, its slip stiffness
  /// scaled by `stiffness_scale` (k_i).
  double slipRate(Wheel w, const OperatingPoint& op, double vx,
                  double stiffness_scale = 1.0) const {
    const bool front = w == Wheel::kFront;
    const SimplifiedMf& tyre = front ? op.front : op.rear;
    const double fz = front ? op.fz.front : op.fz.rear;
    return slipModeRate(stiffness_scale * tyre.slipStiffness(std::max(fz, 0.0)), radius(w),
                        inertia(w), vx, model_.v_min);
  }
  /// The faster of the two wheels' slip modes (stiffness scales k_1, k_2).
  double slipRate(const OperatingPoint& op, double vx, double k_front = 1.0,
                  double k_rear = 1.0) const {
    return std::max(slipRate(Wheel::kFront, op, vx, k_front),
                    slipRate(Wheel::kRear, op, vx, k_rear));
  }
  /// RK4 sub-steps over dt for the slip-mode rate lambda (rk4Substeps with this model's
  /// stiffness_limit and max_substeps).
  int substeps(double dt, double lambda) const {
    return rk4Substeps(dt, lambda, settings_.stiffness_limit, settings_.max_substeps);
  }
  /// RK4 sub-steps over dt for both wheels' slip modes at speed vx.
  int substeps(double dt, const OperatingPoint& op, double vx) const {
    return substeps(dt, slipRate(op, vx));
  }

  /// Continuous right-hand side dx/dt of the plant state x = [v_x, omega_1, omega_2] with the
  /// torques u and the operating point op held; a tyre that is not active gives no force.
  template <class T>
  PlantState<T> derivative(const PlantState<T>& x, const ModelParameters<T>& theta,
                           const WheelTorques& u, const OperatingPoint& op,
                           ActiveTyres active = ActiveTyres::kBoth) const {
    const T& mu = theta(theta::kMu);
    const T& k1 = theta(theta::kStiffnessFront);
    const T& k2 = theta(theta::kStiffnessRear);
    const auto fx1 = [&](const T& fz, const T& kappa) {
      return active == ActiveTyres::kRearOnly ? T(0.0) : op.front.fx(fz, kappa, mu, k1);
    };
    const auto fx2 = [&](const T& fz, const T& kappa) {
      return active == ActiveTyres::kFrontOnly ? T(0.0) : op.rear.fx(fz, kappa, mu, k2);
    };
    const BikeParameters& b = model_.bike;
    const WheelRadii<T> radii{T(b.radius_front), T(b.radius_rear) * theta(theta::kRadiusScale)};
    PlantState<T> dx = planarDynamics<T>(b, radii, x, theta(theta::kTorqueScaleFront) * T(u.front),
                                         theta(theta::kTorqueScaleRear) * T(u.rear), T(op.fz.front),
                                         T(op.fz.rear), fx1, fx2, model_.v_min);
    dx(kVx) -= theta(theta::kGrade);
    return dx;
  }

  /// y = [a_x, omega_1, omega_2] at x, a_x = dv_x/dt + gamma + b of derivative() (the specific
  /// force (F_x1 + F_x2 - F_res)/m plus the accelerometer offset).
  template <class T>
  ModelMeasurement<T> measurement(const PlantState<T>& x, const ModelParameters<T>& theta,
                                  const WheelTorques& u, const OperatingPoint& op) const {
    ModelMeasurement<T> y;
    y(measurement::kAx) =
        derivative<T>(x, theta, u, op)(kVx) + theta(theta::kGrade) + theta(theta::kAxOffset);
    y(measurement::kOmega1) = x(kOmega1);
    y(measurement::kOmega2) = x(kOmega2);
    return y;
  }

  /// x(t + dt) by RK4 in `substeps` steps with u, op and theta held. `first_stage` (optional)
  /// is derivative(x) when the caller has it already.
  template <class T>
  PlantState<T> step(const PlantState<T>& x, const ModelParameters<T>& theta, const WheelTorques& u,
                     const OperatingPoint& op, double dt, int substeps,
                     const PlantState<T>* first_stage = nullptr) const {
    return rungeKutta4([&](const PlantState<T>& s) { return derivative<T>(s, theta, u, op); }, x,
                       dt, substeps, first_stage);
  }

 private:
  EstimatorModel model_;
  FrictionModelSettings settings_;
};

}  // namespace motomu
