#pragma once
/// @file integration.hpp
/// Classic fourth-order Runge-Kutta and the sub-step rule of the fast wheel-slip mode, shared
/// by the plant (plant.cpp) and the estimators' friction model (friction_model.hpp).
///
/// Slip mode of wheel i (linearised I_i domega_i/dt = -r_i K_x,i (omega_i r_i - v_x) / v):
///   lambda_i = r_i^2 K_x,i / (I_i max(|v_x|, v_min))   [1/s],   tau_i = 1 / lambda_i.
/// RK4 is stable on the negative real axis for h lambda < 2.785, so a step dt is split into
///   n = ceil(dt lambda / limit)  sub-steps, clamped to [1, max_substeps].

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace motomu {

/// Fast slip-mode rate lambda = r^2 K_x / (I max(|v_x|, v_min)) of one wheel (1/s); a
/// non-positive slip stiffness gives 0 (no stiff mode).
inline double slipModeRate(double slip_stiffness, double radius, double inertia, double vx,
                           double v_min) {
  return radius * radius * std::max(slip_stiffness, 0.0) /
         (inertia * std::max(std::abs(vx), v_min));
}

/// Number of RK4 sub-steps over dt so that h lambda <= limit, in [1, max_substeps]
/// (n = ceil(dt lambda / limit); a NaN or non-positive product gives 1).
inline int rk4Substeps(double dt, double lambda, double limit, int max_substeps) {
  const double n = std::ceil(dt * lambda / limit);
  if (!(n > 1.0)) return 1;
  return n >= max_substeps ? max_substeps : static_cast<int>(n);
}

/// Classic RK4 with `substeps` equal steps h = dt / substeps over dt for an autonomous
/// right-hand side xdot = rhs(x) (inputs held over the interval, zero-order hold):
///   k1 = f(x), k2 = f(x + h/2 k1), k3 = f(x + h/2 k2), k4 = f(x + h k3),
///   x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4).
/// `first_stage`, if given, is k1 of the first step (f(x0), already evaluated by the caller).
/// Works for any scalar (double, AutoDiffScalar, jets); a caller that must act between the
/// steps (the plant's brake projection) calls it once per step with substeps = 1.
template <class Vec, class Rhs>
Vec rungeKutta4(const Rhs& rhs, const Vec& x0, double dt, int substeps,
                const Vec* first_stage = nullptr) {
  using T = typename Vec::Scalar;
  const double h = dt / substeps;
  const T half(0.5 * h), full(h), sixth(h / 6.0);
  Vec x = x0;
  for (int s = 0; s < substeps; ++s) {
    const Vec k1 = (s == 0 && first_stage) ? *first_stage : rhs(x);
    const Vec k2 = rhs(Vec(x + half * k1));
    const Vec k3 = rhs(Vec(x + half * k2));
    const Vec k4 = rhs(Vec(x + full * k3));
    x += sixth * (k1 + T(2.0) * k2 + T(2.0) * k3 + k4);
  }
  return x;
}

}  // namespace motomu
