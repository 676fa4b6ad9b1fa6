#pragma once
/// @file autodiff.hpp
/// Forward-mode AD types for the MHE: the estimators' AdScalar (core/autodiff.hpp; first
/// derivatives: Jacobians, Gauss-Newton Hessian) and Jet2, a second-order forward jet (exact
/// Hessian).

#include <Eigen/Core>
#include <cmath>

#include "motomu/core/autodiff.hpp"

namespace motomu::mhe {

/// Second-order forward AD scalar ("jet" of order 2) in N directions: value v, gradient g and
/// Hessian H of the expression with respect to the seeded inputs. Every operation applies the
/// chain rule to second order; for a unary f:
///   f(x).v = f(v),  f(x).g = f'(v) g,  f(x).H = f'(v) H + f''(v) g g^T,
/// and for a product  (ab).H = a H_b + b H_a + g_a g_b^T + g_b g_a^T.
/// Used for the exact Hessian of the MHE: nesting Eigen's AutoDiffScalar does not compile
/// through the shared models (the tyre's atan for AutoDiffScalar takes a double value).
template <int N>
struct Jet2 {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  double v = 0.0;
  Vec g = Vec::Zero();
  Mat H = Mat::Zero();

  Jet2() = default;
  Jet2(double c) : v(c) {}  // NOLINT: implicit, constants mix freely with jets
  /// The input variable number i with value x.
  static Jet2 variable(double x, int i) {
    Jet2 j(x);
    j.g(i) = 1.0;
    return j;
  }
  /// f(this) from f, f' and f'' at v.
  Jet2 chain(double f0, double f1, double f2) const {
    Jet2 r(f0);
    r.g = f1 * g;
    r.H = f1 * H + f2 * g * g.transpose();
    return r;
  }
  Jet2& operator+=(const Jet2& b) {
    v += b.v, g += b.g, H += b.H;
    return *this;
  }
  Jet2& operator-=(const Jet2& b) {
    v -= b.v, g -= b.g, H -= b.H;
    return *this;
  }
  Jet2& operator*=(const Jet2& b) { return *this = *this * b; }
  Jet2& operator/=(const Jet2& b) { return *this = *this / b; }

  friend Jet2 operator-(const Jet2& a) {
    Jet2 r;
    r.v = -a.v, r.g = -a.g, r.H = -a.H;
    return r;
  }
  friend Jet2 operator+(Jet2 a, const Jet2& b) { return a += b; }
  friend Jet2 operator-(Jet2 a, const Jet2& b) { return a -= b; }
  friend Jet2 operator*(const Jet2& a, const Jet2& b) {
    Jet2 r(a.v * b.v);
    r.g = a.v * b.g + b.v * a.g;
    const Mat outer = a.g * b.g.transpose();
    r.H = a.v * b.H + b.v * a.H + outer + outer.transpose();
    return r;
  }
  friend Jet2 operator/(const Jet2& a, const Jet2& b) {
    const double inv = 1.0 / b.v;
    return a * b.chain(inv, -inv * inv, 2.0 * inv * inv * inv);  // d(1/x) = -1/x^2, 2/x^3
  }
  friend Jet2 operator+(Jet2 a, double b) { return a.v += b, a; }
  friend Jet2 operator+(double a, Jet2 b) { return b.v += a, b; }
  friend Jet2 operator-(Jet2 a, double b) { return a.v -= b, a; }
  friend Jet2 operator-(double a, const Jet2& b) { return -b + a; }
  friend Jet2 operator*(Jet2 a, double b) {
    a.v *= b, a.g *= b, a.H *= b;
    return a;
  }
  friend Jet2 operator*(double a, const Jet2& b) { return b * a; }
  friend Jet2 operator/(const Jet2& a, double b) { return a * (1.0 / b); }
  friend Jet2 operator/(double a, const Jet2& b) { return Jet2(a) / b; }

#define MOTOMU_JET2_COMPARE(op)                                                \
  friend bool operator op(const Jet2& a, const Jet2& b) { return a.v op b.v; } \
  friend bool operator op(const Jet2& a, double b) { return a.v op b; }        \
  friend bool operator op(double a, const Jet2& b) { return a op b.v; }
  MOTOMU_JET2_COMPARE(<)
  MOTOMU_JET2_COMPARE(>)
  MOTOMU_JET2_COMPARE(<=)
  MOTOMU_JET2_COMPARE(>=)
  MOTOMU_JET2_COMPARE(==)
  MOTOMU_JET2_COMPARE(!=)
#undef MOTOMU_JET2_COMPARE

  // Elementary functions, found by ADL from the models' unqualified calls.
  friend Jet2 sin(const Jet2& x) {
    const double s = std::sin(x.v), c = std::cos(x.v);
    return x.chain(s, c, -s);
  }
  friend Jet2 cos(const Jet2& x) {
    const double s = std::sin(x.v), c = std::cos(x.v);
    return x.chain(c, -s, -c);
  }
  friend Jet2 atan(const Jet2& x) {  // d atan = 1/(1+x^2), d^2 atan = -2x/(1+x^2)^2
    const double d = 1.0 / (1.0 + x.v * x.v);
    return x.chain(std::atan(x.v), d, -2.0 * x.v * d * d);
  }
  friend Jet2 exp(const Jet2& x) {
    const double e = std::exp(x.v);
    return x.chain(e, e, e);
  }
  friend Jet2 log(const Jet2& x) { return x.chain(std::log(x.v), 1.0 / x.v, -1.0 / (x.v * x.v)); }
  friend Jet2 sqrt(const Jet2& x) {  // d sqrt = 1/(2 s), d^2 sqrt = -1/(4 s^3)
    const double s = std::sqrt(x.v);
    return x.chain(s, 0.5 / s, -0.25 / (s * s * s));
  }
  friend Jet2 abs(const Jet2& x) { return x.v < 0.0 ? -x : x; }
};

}  // namespace motomu::mhe

namespace Eigen {
/// Jet2 as an Eigen scalar (PlantState<Jet2> etc.).
template <int N>
struct NumTraits<motomu::mhe::Jet2<N>> : GenericNumTraits<double> {
  using Real = motomu::mhe::Jet2<N>;
  using NonInteger = motomu::mhe::Jet2<N>;
  using Nested = motomu::mhe::Jet2<N>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1 + N + N * N,
    AddCost = 1 + N + N * N,
    MulCost = 3 * (1 + N + N * N)
  };
};
}  // namespace Eigen
