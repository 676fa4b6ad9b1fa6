#pragma once
/// @file models.hpp
/// Process and measurement models of the two friction EKFs, written once as templates on the
/// scalar (double or AutoDiffScalar) on top of the shared planar three-DOF motorcycle model and
/// the simplified Magic Formula of `models/` (Klinger et al., Fig. 2):
///   m dv_x/dt       = F_x1 + F_x2 - F_res(v_x),     I_i domega_i/dt = T_i - r_i F_xi,
///   F_xi = F_x(F_zi, kappa_i, mu_max)  (simplified MF, one mu_max for both tyres),
///   dmu_max/dt = 0 (+ random walk in the filter's Q).
/// The accelerometer measures a_x = dv_x/dt = (F_x1 + F_x2 - F_res)/m.
/// The loads F_zi are inputs (from the previous step's measured a_x, as in the paper).
///
/// Discretisation: classic RK4 over the sample interval with `substeps` equal sub-steps chosen
/// from the fast slip mode (see `slipModeRate`), inputs held constant (zero-order hold); the
/// filter's F is the exact Jacobian of this discrete map (AD through the RK4 steps).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "motomu/ekf/ekf_core.hpp"
#include "motomu/models/estimator_factory.hpp"
#include "motomu/models/motorcycle.hpp"
#include "motomu/models/tyre.hpp"

namespace motomu::ekf {

/// Which wheel a single-wheel structure of the paper EKF models.
enum class Wheel { kFront = 0, kRear = 1 };

/// Named indices of the paper EKF (one wheel): state and measurement vectors.
namespace wheel {
enum State : int { kVx = 0, kOmega = 1, kMu = 2, kN = 3 };
enum Measurement : int { kAx = 0, kOmegaMeas = 1, kM = 2 };
}  // namespace wheel

/// Named indices of the joint EKF: state and measurement vectors.
namespace joint {
enum State : int { kVx = 0, kOmega1 = 1, kOmega2 = 2, kMu = 3, kN = 4 };
enum Measurement : int { kAx = 0, kOmega1Meas = 1, kOmega2Meas = 2, kM = 3 };
}  // namespace joint

/// Upper bound of the fast slip-mode rate of wheel i,
///   lambda_i = r_i^2 K_x(F_zi) / (I_i max(|v_x|, v_min))   [1/s],
/// the magnitude of d(domega_i/dt)/domega_i at zero slip (K_x is the largest slope of the
/// simplified MF, so lambda_i bounds the mode everywhere on the curve).
inline double slipModeRate(const SimplifiedMf& tyre, double fz, double radius, double inertia,
                           double vx, double v_min) {
  const double kx = std::max(tyre.slipStiffness(std::max(fz, 0.0)), 0.0);
  return radius * radius * kx / (inertia * std::max(std::abs(vx), v_min));
}

/// Number of RK4 sub-steps over dt so that h lambda <= limit (RK4 is stable on the real axis
/// for h lambda < 2.785), in [1, max_substeps].
inline int rk4Substeps(double dt, double lambda, double limit, int max_substeps) {
  const double n = std::ceil(dt * lambda / limit);
  if (!(n > 1.0)) return 1;
  return n >= max_substeps ? max_substeps : static_cast<int>(n);
}

/// The simplified MF with its slip stiffness frozen at the load fz: K_x(fz) evaluated once
/// (F_z is an input held over the interval, not a state), then the proportional law
/// K = F_z k1 LKX with k1 = K_x(fz) / (fz LKX) returns exactly that value at fz. Saves the
/// exp() of the load law in every AD evaluation; F_x(fz, kappa, mu) is unchanged.
inline SimplifiedMf frozenAtLoad(const SimplifiedMf& tyre, double fz) {
  SimplifiedMf t = tyre;
  const double kx = tyre.slipStiffness(fz);
  t.stiffness_law = SlipStiffnessLaw::kProportional;
  t.kx1 = fz > 0.0 && t.lkx != 0.0 ? kx / (fz * t.lkx) : 0.0;
  return t;
}

/// frozenAtLoad with a one-entry cache (the load is the same for all evaluations of a step).
/// Not thread-safe, like the estimators that own it.
class FrozenTyre {
 public:
  explicit FrozenTyre(const SimplifiedMf& tyre) : tyre_(tyre), frozen_(frozenAtLoad(tyre, 0.0)) {}
  const SimplifiedMf& at(double fz) const {
    if (fz != fz_) {
      frozen_ = frozenAtLoad(tyre_, fz);
      fz_ = fz;
    }
    return frozen_;
  }
  const SimplifiedMf& tyre() const { return tyre_; }

 private:
  SimplifiedMf tyre_;
  mutable SimplifiedMf frozen_;
  mutable double fz_ = 0.0;
};

/// Inputs held over one sample interval.
struct ModelInput {
  double dt = 1e-3;           ///< s
  double torque_front = 0.0;  ///< T_1, N m
  double torque_rear = 0.0;   ///< T_2, N m
  double fz_front = 0.0;      ///< F_z1, N
  double fz_rear = 0.0;       ///< F_z2, N
  int substeps = 1;           ///< RK4 sub-steps over dt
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
  using Input = ModelInput;
  template <class T>
  using StateT = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using MeasT = Eigen::Matrix<T, kMeasurements, 1>;

  SingleWheelModel(const EstimatorModel& model, Wheel wheel, bool free_wheel_inertia = true)
      : bike_(model.bike),
        tyre_(wheel == Wheel::kFront ? model.front : model.rear),
        frozen_(tyre_),
        wheel_(wheel),
        v_min_(model.v_min) {
    const double io = wheel == Wheel::kFront ? bike_.inertia_rear : bike_.inertia_front;
    const double ro = wheel == Wheel::kFront ? bike_.radius_rear : bike_.radius_front;
    mass_ratio_ = free_wheel_inertia ? bike_.mass / (bike_.mass + io / (ro * ro)) : 1.0;
  }

  Wheel wheel() const { return wheel_; }
  double radius() const { return wheel_ == Wheel::kFront ? bike_.radius_front : bike_.radius_rear; }
  double inertia() const {
    return wheel_ == Wheel::kFront ? bike_.inertia_front : bike_.inertia_rear;
  }
  double torque(const Input& u) const {
    return wheel_ == Wheel::kFront ? u.torque_front : u.torque_rear;
  }
  double load(const Input& u) const { return wheel_ == Wheel::kFront ? u.fz_front : u.fz_rear; }
  const SimplifiedMf& tyre() const { return tyre_; }
  const BikeParameters& bike() const { return bike_; }
  double vMin() const { return v_min_; }

  /// Slip-mode rate of the modelled wheel at speed vx (see slipModeRate).
  double slipRate(const Input& u, double vx) const {
    return slipModeRate(frozen_.at(load(u)), load(u), radius(), inertia(), vx, v_min_);
  }

  /// Continuous-time right-hand side, from the shared planarDynamics with the other wheel's
  /// force set to zero.
  template <class T>
  StateT<T> derivative(const StateT<T>& x, const Input& u, T* ax = nullptr) const {
    return derivativeWith(x, u, frozen_.at(load(u)), ax);
  }

  /// x_k = RK4(x_{k-1}) over u.dt with u.substeps sub-steps.
  template <class T>
  StateT<T> transition(const StateT<T>& x, const Input& u) const {
    const SimplifiedMf& tyre = frozen_.at(load(u));
    return rungeKutta4<T, kStates>(
        [&](const StateT<T>& s) { return derivativeWith(s, u, tyre, static_cast<T*>(nullptr)); }, x,
        u.dt, u.substeps);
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
  template <class T>
  StateT<T> derivativeWith(const StateT<T>& x, const Input& u, const SimplifiedMf& tyre,
                           T* ax) const {
    const bool front = wheel_ == Wheel::kFront;
    const T mu = x(wheel::kMu);
    PlantState<T> p;
    p(kVx) = x(wheel::kVx);
    p(kOmega1) = front ? x(wheel::kOmega) : x(wheel::kVx) / T(bike_.radius_front);
    p(kOmega2) = front ? x(wheel::kVx) / T(bike_.radius_rear) : x(wheel::kOmega);
    auto active = [&](const T& fz, const T& kappa) { return tyre.fx(fz, kappa, mu); };
    auto free_rolling = [](const T&, const T&) { return T(0.0); };
    const T t1(front ? u.torque_front : 0.0), t2(front ? 0.0 : u.torque_rear);
    const T fz1(u.fz_front), fz2(u.fz_rear);
    const PlantState<T> dp =
        front ? planarDynamics<T>(bike_, p, t1, t2, fz1, fz2, active, free_rolling, v_min_)
              : planarDynamics<T>(bike_, p, t1, t2, fz1, fz2, free_rolling, active, v_min_);
    StateT<T> dx;
    dx(wheel::kVx) = dp(kVx) * T(mass_ratio_);  // (F_xi - F_res) / m_eff
    dx(wheel::kOmega) = front ? dp(kOmega1) : dp(kOmega2);
    dx(wheel::kMu) = T(0.0);
    if (ax) *ax = dx(wheel::kVx);
    return dx;
  }

  BikeParameters bike_;
  SimplifiedMf tyre_;
  FrozenTyre frozen_;
  Wheel wheel_;
  double v_min_;
  double mass_ratio_ = 1.0;  ///< m / m_eff, m_eff = m + I_o / r_o^2 (or 1: F_xo = 0)
};

/// The joint structure: states [v_x, omega_1, omega_2, mu_max], inputs T_1, T_2, measurements
/// [a_x, omega_1, omega_2], one mu_max for both tyres.
class JointModel {
 public:
  static constexpr int kStates = joint::kN;
  static constexpr int kMeasurements = joint::kM;
  using Input = ModelInput;
  template <class T>
  using StateT = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using MeasT = Eigen::Matrix<T, kMeasurements, 1>;

  explicit JointModel(const EstimatorModel& model)
      : bike_(model.bike),
        front_(model.front),
        rear_(model.rear),
        frozen_front_(model.front),
        frozen_rear_(model.rear),
        v_min_(model.v_min) {}

  const BikeParameters& bike() const { return bike_; }
  const SimplifiedMf& front() const { return front_; }
  const SimplifiedMf& rear() const { return rear_; }
  double vMin() const { return v_min_; }

  /// The faster of the two wheels' slip modes at speed vx.
  double slipRate(const Input& u, double vx) const {
    return std::max(slipModeRate(frozen_front_.at(u.fz_front), u.fz_front, bike_.radius_front,
                                 bike_.inertia_front, vx, v_min_),
                    slipModeRate(frozen_rear_.at(u.fz_rear), u.fz_rear, bike_.radius_rear,
                                 bike_.inertia_rear, vx, v_min_));
  }

  template <class T>
  StateT<T> derivative(const StateT<T>& x, const Input& u, T* ax = nullptr) const {
    return derivativeWith(x, u, frozen_front_.at(u.fz_front), frozen_rear_.at(u.fz_rear), ax);
  }

  template <class T>
  StateT<T> transition(const StateT<T>& x, const Input& u) const {
    const SimplifiedMf& front = frozen_front_.at(u.fz_front);
    const SimplifiedMf& rear = frozen_rear_.at(u.fz_rear);
    return rungeKutta4<T, kStates>(
        [&](const StateT<T>& s) {
          return derivativeWith(s, u, front, rear, static_cast<T*>(nullptr));
        },
        x, u.dt, u.substeps);
  }

  template <class T>
  MeasT<T> measurement(const StateT<T>& x, const Input& u) const {
    T ax;
    derivative(x, u, &ax);
    MeasT<T> y;
    y(joint::kAx) = ax;
    y(joint::kOmega1Meas) = x(joint::kOmega1);
    y(joint::kOmega2Meas) = x(joint::kOmega2);
    return y;
  }

 private:
  template <class T>
  StateT<T> derivativeWith(const StateT<T>& x, const Input& u, const SimplifiedMf& front,
                           const SimplifiedMf& rear, T* ax) const {
    const T mu = x(joint::kMu);
    PlantState<T> p;
    p(kVx) = x(joint::kVx);
    p(kOmega1) = x(joint::kOmega1);
    p(kOmega2) = x(joint::kOmega2);
    auto fx1 = [&](const T& fz, const T& kappa) { return front.fx(fz, kappa, mu); };
    auto fx2 = [&](const T& fz, const T& kappa) { return rear.fx(fz, kappa, mu); };
    const PlantState<T> dp = planarDynamics<T>(bike_, p, T(u.torque_front), T(u.torque_rear),
                                               T(u.fz_front), T(u.fz_rear), fx1, fx2, v_min_);
    StateT<T> dx;
    dx(joint::kVx) = dp(kVx);
    dx(joint::kOmega1) = dp(kOmega1);
    dx(joint::kOmega2) = dp(kOmega2);
    dx(joint::kMu) = T(0.0);
    if (ax) *ax = dp(kVx);
    return dx;
  }

  BikeParameters bike_;
  SimplifiedMf front_;
  SimplifiedMf rear_;
  FrozenTyre frozen_front_, frozen_rear_;
  double v_min_;
};

}  // namespace motomu::ekf
