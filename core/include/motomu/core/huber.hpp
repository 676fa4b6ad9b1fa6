#pragma once
/// @file huber.hpp
/// The Huber loss of the robust least squares (identification's `Loss`): its value, first and
/// second derivative, the IRLS weight and the rooted residual for least-squares solvers.

#include <cmath>

namespace motomu {

/// The Huber loss of a residual r with threshold delta (delta <= 0: the plain square):
///
///   rho(r) = r^2 / 2                      |r| <= delta
///   rho(r) = delta |r| - delta^2 / 2      |r| >  delta
///
/// quadratic inside, linear beyond, continuous with its first derivative at |r| = delta. A
/// residual exactly at the threshold counts as inside.
struct HuberLoss {
  double delta = 0.0;  ///< threshold in the residual's unit; <= 0 means the plain square

  /// True when the loss is Huber, false when it is the plain square.
  bool active() const { return delta > 0.0; }
  /// True where rho is the quadratic branch: |r| <= delta, or always for the plain square.
  bool inside(double r) const { return !active() || std::abs(r) <= delta; }

  /// rho(r) = r^2 / 2 inside, (2 delta |r| - delta^2) / 2 beyond.
  double value(double r) const {
    return inside(r) ? 0.5 * (r * r) : 0.5 * (2.0 * delta * std::abs(r) - delta * delta);
  }
  /// rho'(r) = r inside, delta sign(r) beyond.
  double derivative(double r) const {
    if (inside(r)) return r;
    return r > 0 ? delta : -delta;
  }
  /// rho''(r) = 1 inside, 0 beyond (the inside value at |r| = delta).
  double secondDerivative(double r) const { return inside(r) ? 1.0 : 0.0; }
  /// The IRLS weight rho'(r) / r = min(1, delta / |r|) (1 for the plain square).
  double weight(double r) const { return inside(r) ? 1.0 : delta / std::abs(r); }
  /// The rooted residual t(r) = sign(r) sqrt(2 rho(r)), so that t^2 / 2 = rho(r): the robust
  /// cost as a plain sum of squares (t = r inside), for least-squares solvers.
  double root(double r) const {
    if (inside(r)) return r;
    return std::copysign(std::sqrt(2.0 * delta * std::abs(r) - delta * delta), r);
  }
  /// dt/dr = rho'(r) / t(r): 1 inside, delta / sqrt(2 delta |r| - delta^2) beyond.
  double rootDerivative(double r) const {
    if (inside(r)) return 1.0;
    return delta / std::sqrt(2.0 * delta * std::abs(r) - delta * delta);
  }
};

}  // namespace motomu
