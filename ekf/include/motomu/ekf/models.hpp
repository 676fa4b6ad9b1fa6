#pragma once
/// @file models.hpp
/// The two friction EKFs' state layouts on the shared estimator model (FrictionModel,
/// estimation/friction_model.hpp: derivative, loads, frozen tyres, sub-step rule, RK4), templates on
/// the scalar (double or AdScalar) (Klinger et al., Fig. 2):
///   m dv_x/dt       = F_x1 + F_x2 - F_res(v_x),     I_i domega_i/dt = T_i - r_i F_xi,
///   F_xi = F_x(F_zi, kappa_i, mu_max)  (simplified MF, one mu_max for both tyres),
///   dmu_max/dt = 0 (+ random walk in the filter's Q).
/// The accelerometer measures a_x = dv_x/dt = (F_x1 + F_x2 - F_res)/m.
/// The loads F_zi are inputs (from the previous step's measured a_x, as in the paper).
///
/// Discretisation: classic RK4 over the sample interval with `substeps` equal sub-steps chosen
/// from the fast slip mode (integration.hpp), inputs held constant (zero-order hold); the
/// filter's F is the exact Jacobian of this discrete map (AD through the RK4 steps).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "motomu/core/integration.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/friction_model.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu::ekf {

/// Which wheel a single-wheel structure of the paper EKF models.
using motomu::Wheel;

/// Named indices of the paper EKF (one wheel): state and measurement vectors.
namespace wheel {
enum State : int { kVx = 0, kOmega = 1, kMu = 2, kN = 3 };
enum Measurement : int { kAx = 0, kOmegaMeas = 1, kM = 2 };
}  // namespace wheel

/// Named indices of the joint EKF: state and measurement vectors (the augmented state of
/// the shared model: [v_x, omega_1, omega_2, mu_max] and, when the slip stiffness is
/// estimated, its bounded coordinate(s) s from kStiffness on; the accelerometer offset b, when
/// estimated, is the last state, JointModelT::kOffsetIndex).
namespace joint {
enum State : int {
  kVx = augmented::kVx,
  kOmega1 = augmented::kOmega1,
  kOmega2 = augmented::kOmega2,
  kMu = augmented::kMu,
  kStiffness = augmented::kStiffness,  ///< first stiffness coordinate (if estimated)
  kN = augmented::kStiffness           ///< states without stiffness coordinates
};
enum Measurement : int {
  kAx = measurement::kAx,
  kOmega1Meas = measurement::kOmega1,
  kOmega2Meas = measurement::kOmega2,
  kM = measurement::kN
};
}  // namespace joint

/// Inputs held over one sample interval.
struct ModelInput {
  double dt = 1e-3;      ///< s
  WheelTorques torques;  ///< T_1, T_2 held over dt (the inactive wheel's is 0 in ekf-paper)
  OperatingPoint op;     ///< loads F_zi and the tyres frozen at them
  int substeps = 1;      ///< RK4 sub-steps over dt
};

/// The paper's single-wheel structure: states [v_x, omega_i, mu_max], input T_i, measurements
/// [a_x, omega_i]. The other wheel o is presumed free rolling (kappa_o = 0, omega_o = v_x/r_o,
/// not a state). Its tyre force is then what spins it up or down with the bike,
///   F_xo = -(I_o / r_o^2) dv_x/dt    (I_o domega_o/dt = -r_o F_xo, T_o = 0),
/// so m dv_x/dt = F_xi + F_xo - F_res gives
///   dv_x/dt = a_x = (F_xi - F_res) / (m + I_o / r_o^2)           (free_wheel_inertia = true),
/// or, with the paper's plain F_xo = 0,  a_x = (F_xi - F_res) / m   (free_wheel_inertia = false).
class SingleWheelModel {
 public:
  static constexpr int kStates = wheel::kN;
  static constexpr int kMeasurements = wheel::kM;
  static constexpr int kMuIndex = wheel::kMu;
  using Input = ModelInput;
  template <class T>
  using StateT = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using MeasT = Eigen::Matrix<T, kMeasurements, 1>;

  SingleWheelModel(const FrictionModel& model, Wheel wheel, bool free_wheel_inertia = true)
      : model_(model), wheel_(wheel) {
    const Wheel other = wheel == Wheel::kFront ? Wheel::kRear : Wheel::kFront;
    const double io = model_.inertia(other), ro = model_.radius(other);
    const double mass = model_.bike().mass;
    mass_ratio_ = free_wheel_inertia ? mass / (mass + io / (ro * ro)) : 1.0;
  }

  Wheel wheel() const { return wheel_; }
  double radius() const { return model_.radius(wheel_); }
  double inertia() const { return model_.inertia(wheel_); }
  const FrictionModel& model() const { return model_; }
  const BikeParameters& bike() const { return model_.bike(); }
  double vMin() const { return model_.vMin(); }

  /// Slip-mode rate of the modelled wheel at speed vx (integration.hpp).
  double slipRate(const Input& u, double vx) const { return model_.slipRate(wheel_, u.op, vx); }

  /// Continuous-time right-hand side: the shared model's with the other wheel free rolling.
  template <class T>
  StateT<T> derivative(const StateT<T>& x, const Input& u, T* ax = nullptr) const {
    const bool front = wheel_ == Wheel::kFront;
    const BikeParameters& b = model_.bike();
    PlantState<T> p;
    p(kVx) = x(wheel::kVx);
    p(kOmega1) = front ? x(wheel::kOmega) : x(wheel::kVx) / T(b.radius_front);
    p(kOmega2) = front ? x(wheel::kVx) / T(b.radius_rear) : x(wheel::kOmega);
    const ModelParameters<T> theta = modelParameters<T>(x(wheel::kMu));
    const WheelTorques torques{front ? u.torques.front : 0.0, front ? 0.0 : u.torques.rear};
    const PlantState<T> dp = model_.derivative<T>(
        p, theta, torques, u.op, front ? ActiveTyres::kFrontOnly : ActiveTyres::kRearOnly);
    StateT<T> dx;
    dx(wheel::kVx) = dp(kVx) * T(mass_ratio_);  // (F_xi - F_res) / m_eff
    dx(wheel::kOmega) = front ? dp(kOmega1) : dp(kOmega2);
    dx(wheel::kMu) = T(0.0);
    if (ax) *ax = dx(wheel::kVx);
    return dx;
  }

  /// x_k = RK4(x_{k-1}) over u.dt with u.substeps sub-steps.
  template <class T>
  StateT<T> transition(const StateT<T>& x, const Input& u) const {
    return rungeKutta4([&](const StateT<T>& s) { return derivative<T>(s, u); }, x, u.dt,
                       u.substeps);
  }

  /// y = [a_x, omega_i] at the state x (a_x = dv_x/dt of the model).
  template <class T>
  MeasT<T> measurement(const StateT<T>& x, const Input& u) const {
    T ax;
    derivative(x, u, &ax);
    MeasT<T> y;
    y(wheel::kAx) = ax;
    y(wheel::kOmegaMeas) = x(wheel::kOmega);
    return y;
  }

 private:
  FrictionModel model_;
  Wheel wheel_;
  double mass_ratio_ = 1.0;  ///< m / m_eff, m_eff = m + I_o / r_o^2 (or 1: F_xo = 0)
};

/// Which sensor and road errors the joint EKF carries as states (after the stiffness
/// coordinates, in the order of theta: b, gamma, rho, c_1, c_2).
enum class ErrorStates {
  kNone,      ///< none: the errors at their nominal values
  kAxOffset,  ///< the accelerometer offset b only
  /// all five; an error whose option is `fixed` is a consider state at its nominal value (a
  /// tiny prior variance, no random walk, never updated)
  kAll
};

/// The joint structure: states [v_x, omega_1, omega_2, mu_max, s_1 .. s_NK, errors], inputs
/// T_1, T_2, measurements [a_x, omega_1, omega_2], one mu_max for both tyres. NK stiffness
/// coordinates: 0 (the presumed K_x, k_1 = k_2 = 1), 1 (one scale for both tyres, k_1 = k_2 =
/// k(s_1)) or 2 (k_i = k(s_i) per tyre), k(s) the BoundedScale of the shared model; ds/dt = 0
/// (+ random walk in the filter's Q). The error states (E) are entries of the shared model's
/// theta (friction_model.hpp), each d/dt = 0 (+ random walk):
///   a_x = dv_x/dt + gamma + b,   m dv_x/dt = F_x1 + F_x2 - F_res - m gamma,
///   I_i domega_i/dt = c_i T_i - r_i F_xi,   kappa_2 with the rear radius rho r_2.
template <int NK, ErrorStates E = ErrorStates::kNone>
class JointModelT {
 public:
  static_assert(NK >= 0 && NK <= 2, "0, 1 or 2 stiffness coordinates");
  static constexpr int kStiffnessStates = NK;
  static constexpr int kErrorStates =
      E == ErrorStates::kAll ? theta::kErrorCount : (E == ErrorStates::kAxOffset ? 1 : 0);
  static constexpr int kStates = joint::kN + NK + kErrorStates;
  /// Index of b, the first error state (kStates when none is estimated).
  static constexpr int kOffsetIndex = joint::kN + NK;
  static constexpr int kMeasurements = joint::kM;
  static constexpr int kMuIndex = joint::kMu;
  using Input = ModelInput;
  template <class T>
  using StateT = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using MeasT = Eigen::Matrix<T, kMeasurements, 1>;

  explicit JointModelT(const FrictionModel& model, BoundedScale bounds = {})
      : model_(model), bounds_(bounds) {}

  const FrictionModel& model() const { return model_; }
  const BikeParameters& bike() const { return model_.bike(); }
  const BoundedScale& stiffnessBounds() const { return bounds_; }
  double vMin() const { return model_.vMin(); }

  /// theta = [mu_max, k_1, k_2, b, gamma, rho, c_1, c_2] of the state x (the errors not in
  /// the state at their nominal values).
  template <class T>
  ModelParameters<T> parameters(const StateT<T>& x) const {
    ModelParameters<T> th;
    if constexpr (NK == 0) {
      th = modelParameters<T>(x(joint::kMu));
    } else if constexpr (NK == 1) {
      const T k = bounds_.scale<T>(x(joint::kStiffness));
      th = modelParameters<T>(x(joint::kMu), k, k);
    } else {
      th = modelParameters<T>(x(joint::kMu), bounds_.scale<T>(x(joint::kStiffness)),
                              bounds_.scale<T>(x(joint::kStiffness + 1)));
    }
    for (int i = 0; i < kErrorStates; ++i) th(theta::kAxOffset + i) = x(kOffsetIndex + i);
    if (has_known_) {  // setKnownParameters(): the entries that are not states
      if constexpr (NK == 0) {
        th(theta::kStiffnessFront) = T(known_(theta::kStiffnessFront));
        th(theta::kStiffnessRear) = T(known_(theta::kStiffnessRear));
      }
      for (int i = kErrorStates; i < theta::kErrorCount; ++i)
        th(theta::kAxOffset + i) = T(known_(theta::kAxOffset + i));
    }
    return th;
  }

  /// Known values of the theta entries that are not states of this layout (the stiffness
  /// scales when NK = 0, the errors after the layout's), e.g. a slow estimator's; mu_max and
  /// the entries that are states are ignored. Default: nominal (modelParameters(1.0)).
  void setKnownParameters(const ModelParameters<double>& known) {
    known_ = known;
    has_known_ = true;
  }
  const ModelParameters<double>& knownParameters() const { return known_; }

  /// The faster of the two wheels' slip modes at speed vx, presumed stiffness (k = 1).
  double slipRate(const Input& u, double vx) const { return model_.slipRate(u.op, vx); }
  /// The faster of the two wheels' slip modes at speed vx with the stiffness of state x.
  double slipRate(const Input& u, const StateT<double>& x, double vx) const {
    const ModelParameters<double> th = parameters<double>(x);
    return model_.slipRate(u.op, vx, th(theta::kStiffnessFront), th(theta::kStiffnessRear));
  }

  /// The shared model's right-hand side on [v_x, omega_1, omega_2]; the parameters constant.
  template <class T>
  StateT<T> derivative(const StateT<T>& x, const Input& u, T* ax = nullptr) const {
    return derivative<T>(x, parameters<T>(x), u, ax);
  }

  /// x(t + dt) by RK4: the parameter rows of x have a zero derivative, so every stage carries
  /// the parameters (and their derivatives) of x itself; theta is formed once, not per stage.
  template <class T>
  StateT<T> transition(const StateT<T>& x, const Input& u) const {
    const ModelParameters<T> th = parameters<T>(x);
    return rungeKutta4([&](const StateT<T>& s) { return derivative<T>(s, th, u); }, x, u.dt,
                       u.substeps);
  }

  /// y = [a_x, omega_1, omega_2] of the shared model (a_x = dv_x/dt + gamma + b).
  template <class T>
  MeasT<T> measurement(const StateT<T>& x, const Input& u) const {
    return model_.measurement<T>(x.template head<kPlantStates>(), parameters<T>(x), u.torques,
                                 u.op);
  }

  /// The offset b of the state x (0 when it is not estimated).
  double offset(const StateT<double>& x) const { return error(x, 0); }
  /// Sensor or road error i (theta::kAxOffset + i) of the state x, or its nominal value.
  double error([[maybe_unused]] const StateT<double>& x, int i) const {
    if (i < kErrorStates) return x(kOffsetIndex + i);
    return known_(theta::kAxOffset + i);  // nominal unless setKnownParameters()
  }

 private:
  /// derivative() with theta given (the plant rows; the parameter rows zero).
  template <class T>
  StateT<T> derivative(const StateT<T>& x, const ModelParameters<T>& th, const Input& u,
                       T* ax = nullptr) const {
    const PlantState<T> dp =
        model_.derivative<T>(x.template head<kPlantStates>(), th, u.torques, u.op);
    StateT<T> dx;
    dx.template head<kPlantStates>() = dp;
    dx.template tail<kStates - kPlantStates>().setConstant(T(0.0));
    if (ax) *ax = dp(kVx);
    return dx;
  }

  FrictionModel model_;
  BoundedScale bounds_;
  ModelParameters<double> known_ = modelParameters<double>(1.0);
  bool has_known_ = false;
};

/// The joint structure with the presumed slip stiffness (four states).
using JointModel = JointModelT<0>;

}  // namespace motomu::ekf
