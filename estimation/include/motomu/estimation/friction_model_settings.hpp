#pragma once
/// @file friction_model_settings.hpp
/// The plain settings of the estimators' friction model (friction_model.hpp): which model
/// parameters are estimated, the bounds of a stiffness scale, the load law and the
/// discretisation. No Eigen, no automatic differentiation: the options (estimator_options.hpp)
/// hold these without pulling in the model.

#include <cmath>

namespace motomu {

/// Whether the presumed slip stiffness is taken as it is or estimated.
enum class StiffnessMode {
  kFixed,    ///< k_1 = k_2 = 1: the .tir files' K_x as presumed (the paper's assumption)
  kEstimate  ///< the scale(s) k estimated with mu_max (a slow random walk, bounded)
};

/// Whether the accelerometer's offset is taken as zero or estimated.
enum class AxOffsetMode {
  kFixed,    ///< a_x measures dv_x/dt of the model exactly (no offset)
  kEstimate  ///< a_x = dv_x/dt + b with the offset b a slow random walk (joint EKF)
};

/// A stiffness scale k inside true bounds through an unbounded coordinate s (the joint EKF's
/// state; an EKF update of s can never leave the bounds, so nothing is clamped afterwards):
///   k(s) = k_min + (k_max - k_min) / (1 + exp(-s)),   dk/ds = (k - k_min)(k_max - k) / (k_max - k_min).
struct BoundedScale {
  double min = 0.5;  ///< k_min
  double max = 1.6;  ///< k_max (> k_min)

  template <class T>
  T scale(const T& s) const {
    using std::exp;
    return T(min) + T(max - min) / (T(1.0) + exp(T(-s)));
  }
  /// s(k) for k strictly inside (k_min, k_max).
  double coordinate(double k) const {
    const double u = (k - min) / (max - min);
    return std::log(u / (1.0 - u));
  }
  /// dk/ds at the coordinate s.
  double slope(double s) const {
    const double k = scale(s);
    return (k - min) * (max - k) / (max - min);
  }
};

/// How the quasi-static loads follow from the measured acceleration.
enum class LoadLaw {
  kAcceleration,  ///< F_z from a_x alone (loadsFromAcceleration, the paper's form)
  /// F_z from the ground force S = m a_x + 1/2 rho C_d A v|v| (loadsFromGroundForce: the drag
  /// acts at the c.g. height and transfers load, as in the plant)
  kGroundForce
};

/// Load policy and discretisation of the model.
struct FrictionModelSettings {
  LoadLaw loads = LoadLaw::kAcceleration;  ///< load law
  double load_floor = 0.05;      ///< each F_zi in [floor, m g - floor], floor = load_floor m g
  double stiffness_limit = 2.0;  ///< max h lambda of one RK4 sub-step (stable below 2.785)
  int max_substeps = 16;         ///< cap of the RK4 sub-steps per interval
};

}  // namespace motomu
