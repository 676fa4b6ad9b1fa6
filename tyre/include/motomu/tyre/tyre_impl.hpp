#pragma once
/// @file tyre_impl.hpp
/// Template definitions of tyre.hpp (included at its end). Written for any scalar T with the
/// usual arithmetic, comparisons with double, and exp/sin/atan found by ADL (double,
/// ceres::Jet, Eigen::AutoDiffScalar; atan of AutoDiffScalar is supplied by detail::mfAtan).
/// Branches only test signs of values, never change the differentiable expression.

#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

namespace motomu {
namespace detail {

/// atan for any scalar: std::atan / ADL (double, ceres::Jet) ...
template <class T>
T mfAtan(const T& x) {
  return atan(x);
}

/// ... and for Eigen::AutoDiffScalar, which (Eigen 3.4) has atan2 but no atan:
/// d atan(x) = dx / (1 + x^2).
template <class D>
Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject> mfAtan(
    const Eigen::AutoDiffScalar<D>& x) {
  using Plain = typename Eigen::internal::remove_all<D>::type::PlainObject;
  const double v = x.value();
  return Eigen::AutoDiffScalar<Plain>(std::atan(v), x.derivatives() * (1.0 / (1.0 + v * v)));
}

}  // namespace detail

template <class T, class Coefficients>
LongitudinalForce<T> pureLongitudinalForceWith(const Coefficients& p, double fnomin, double dpi,
                                               const T& fz, const T& kappa, const T& gamma,
                                               const T& vx) {
  using std::exp;
  using std::sin;
  using S = typename std::decay<decltype(p.pcx1)>::type;
  // F'_z0 = LFZO FNOMIN (4.E1); dfz = (F_z - F'_z0) / F'_z0 (4.E2a);
  // dpi = (p - p_i0) / p_i0 (4.E2b), 0 for MF 5.2 (computed by the caller).
  const S fz0 = p.lfzo * fnomin;
  const T dfz = (fz - fz0) / fz0;
  // lambda*_mux = LMUX / (1 + LMUV V_s / V_0) with LMUV = 0 (4.E7); lambda'_mux with A_mu = 1
  // (4.E8), as MF-Tyre and MFeval.
  const S lmux_star = p.lmux;
  const S lmux_prime = lmux_star;

  // C_x = PCX1 LCX (4.E11)
  const S cx = p.pcx1 * p.lcx;
  // mu_x = (PDX1 + PDX2 dfz)(1 + PPX3 dpi + PPX4 dpi^2)(1 - PDX3 gamma^2) lambda*_mux (4.E13)
  const T mux = (p.pdx1 + p.pdx2 * dfz) * (1.0 + p.ppx3 * dpi + p.ppx4 * dpi * dpi) *
                (1.0 - p.pdx3 * gamma * gamma) * lmux_star;
  // D_x = mu_x F_z zeta_1, zeta_1 = 1 (4.E12)
  const T dx = mux * fz;
  // K_xk = F_z (PKX1 + PKX2 dfz) exp(PKX3 dfz)(1 + PPX1 dpi + PPX2 dpi^2) LKX (4.E15)
  const T kxk = fz * (p.pkx1 + p.pkx2 * dfz) * exp(T(p.pkx3 * dfz)) *
                (1.0 + p.ppx1 * dpi + p.ppx2 * dpi * dpi) * p.lkx;
  // B_x = K_xk / (C_x D_x + eps_x sgn D_x), sgn(0) = +1 (4.E16)
  const double sgn_dx = dx >= 0.0 ? 1.0 : -1.0;
  const T bx = kxk / (cx * dx + kMfEpsilonX * sgn_dx);
  // S_Hx = (PHX1 + PHX2 dfz) LHX (4.E17); S_Vx = F_z (PVX1 + PVX2 dfz) LVX lambda'_mux zeta_1
  // (4.E18)
  const T shx = (p.phx1 + p.phx2 * dfz) * p.lhx;
  const T svx = fz * (p.pvx1 + p.pvx2 * dfz) * p.lvx * lmux_prime;
  // kappa_x = kappa + S_Hx (4.E10)
  const T kappa_x = kappa + shx;
  // E_x = (PEX1 + PEX2 dfz + PEX3 dfz^2)(1 - PEX4 sgn kappa_x) LEX, sgn(0) = +1, no clipping
  // (4.E14)
  const double sgn_k = kappa_x >= 0.0 ? 1.0 : -1.0;
  const T ex = (p.pex1 + p.pex2 * dfz + p.pex3 * dfz * dfz) * (1.0 - p.pex4 * sgn_k) * p.lex;
  // F_x0 = D_x sin(C_x atan(B_x kappa_x - E_x (B_x kappa_x - atan(B_x kappa_x)))) + S_Vx (4.E9)
  const T bk = bx * kappa_x;
  T fx = dx * sin(T(cx * detail::mfAtan(T(bk - ex * (bk - detail::mfAtan(bk)))))) + svx;
  // Rolling backwards (V_x < 0): the whole force changes sign (MF-Tyre 6.1, MFeval).
  if (vx < 0.0) fx = -fx;
  return {fx, mux, kxk};
}

template <class T>
LongitudinalForce<T> pureLongitudinalForce(const MfTyre& p, const T& fz, const T& kappa,
                                           const T& gamma, const T& vx, double pressure) {
  return pureLongitudinalForceWith(p, p.fnomin, pressureIncrement(p, pressure), fz, kappa, gamma,
                                   vx);
}

namespace detail {
/// K_x(F_z) of the simplified MF for any coefficient struct (SimplifiedMf::slipStiffness).
template <class T, class Coefficients>
T simplifiedSlipStiffness(const Coefficients& s, const T& fz) {
  using std::exp;
  const T dfz = (fz - s.fz0) / s.fz0;
  switch (s.stiffness_law) {
    case SlipStiffnessLaw::kFull:  // K_x = F_z (k1 + k2 dfz) exp(k3 dfz) LKX
      return fz * (s.kx1 + s.kx2 * dfz) * exp(T(s.kx3 * dfz)) * s.lkx;
    case SlipStiffnessLaw::kLinear:  // K_x = F_z (k1 + k2 dfz) LKX
      return fz * (s.kx1 + s.kx2 * dfz) * s.lkx;
    case SlipStiffnessLaw::kProportional:  // K_x = F_z k1 LKX
    default:
      return fz * (s.kx1 * s.lkx);
  }
}
}  // namespace detail

template <class T>
T SimplifiedMf::slipStiffness(const T& fz) const {
  return detail::simplifiedSlipStiffness(*this, fz);
}

namespace detail {
/// F_x of the simplified MF from its coefficient B (shared by both simplifiedMfForce forms).
template <class T, class Coefficients>
T simplifiedMfFromB(const Coefficients& s, const T& d, const T& b, const T& kappa) {
  using std::sin;
  const bool drive = kappa >= 0.0;
  const T bk = b * kappa;
  // F_x = mu_max F_z sin(C atan(B kappa - E (B kappa - atan(B kappa))))
  if (drive) return d * sin(T(s.c * detail::mfAtan(T(bk - s.e_drive * (bk - detail::mfAtan(bk))))));
  return d * sin(T(s.c * detail::mfAtan(T(bk - s.e_brake * (bk - detail::mfAtan(bk))))));
}

/// The same for Eigen::AutoDiffScalar: the value in double arithmetic (the same operations as
/// above) and the derivatives by the chain rule through the three scalar inputs,
///   dF = sin(C a_2) dd + (dF/d(B kappa)) (kappa dB + B dkappa),
///   dF/d(B kappa) = d C cos(C a_2) / (1 + X^2) (1 - E + E / (1 + (B kappa)^2)),
///   a_1 = atan(B kappa), X = B kappa - E (B kappa - a_1), a_2 = atan(X),
/// three vector operations instead of one per arithmetic step (the EKF's hot path). For
/// coefficient structs with double C and E (a fit differentiating them takes the form above).
template <
    class Coefficients, class D,
    class = std::enable_if_t<std::is_same_v<std::decay_t<decltype(Coefficients::c)>, double> &&
                             std::is_same_v<std::decay_t<decltype(Coefficients::e_drive)>, double>>>
Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject> simplifiedMfFromB(
    const Coefficients& s, const Eigen::AutoDiffScalar<D>& d, const Eigen::AutoDiffScalar<D>& b,
    const Eigen::AutoDiffScalar<D>& kappa) {
  using Plain = typename Eigen::internal::remove_all<D>::type::PlainObject;
  const double dv = d.value(), bv = b.value(), kv = kappa.value();
  const double e = kv >= 0.0 ? s.e_drive : s.e_brake;
  const double bk = bv * kv;
  const double x = bk - e * (bk - std::atan(bk));
  const double a2 = std::atan(x);
  const double sin_ca = std::sin(s.c * a2), cos_ca = std::cos(s.c * a2);
  const double df_dbk = dv * s.c * cos_ca / (1.0 + x * x) * (1.0 - e + e / (1.0 + bk * bk));
  Plain der = sin_ca * d.derivatives();
  der += (df_dbk * kv) * b.derivatives();
  der += (df_dbk * bv) * kappa.derivatives();
  return Eigen::AutoDiffScalar<Plain>(dv * sin_ca, der);
}
}  // namespace detail

template <class T, class Coefficients>
T simplifiedMfForce(const Coefficients& s, const T& fz, const T& kappa, const T& mu_max) {
  const T d = mu_max * fz;  // peak force
  const double sgn_d = d >= 0.0 ? 1.0 : -1.0;
  // B = K_x / (C mu_max F_z + eps sgn(mu_max F_z)), eps as in (4.E16)
  const T b = detail::simplifiedSlipStiffness(s, fz) / (s.c * d + kMfEpsilonX * sgn_d);
  return detail::simplifiedMfFromB(s, d, b, kappa);
}

template <class T, class Coefficients>
T simplifiedMfForce(const Coefficients& s, const T& fz, const T& kappa, const T& mu_max,
                    const T& stiffness_scale) {
  const T d = mu_max * fz;  // peak force
  const double sgn_d = d >= 0.0 ? 1.0 : -1.0;
  // B = k K_x / (C mu_max F_z + eps sgn(mu_max F_z))
  const T b =
      stiffness_scale * detail::simplifiedSlipStiffness(s, fz) / (s.c * d + kMfEpsilonX * sgn_d);
  return detail::simplifiedMfFromB(s, d, b, kappa);
}

template <class T>
T SimplifiedMf::fx(const T& fz, const T& kappa, const T& mu_max) const {
  return simplifiedMfForce(*this, fz, kappa, mu_max);
}

template <class T>
T SimplifiedMf::fx(const T& fz, const T& kappa, const T& mu_max, const T& stiffness_scale) const {
  return simplifiedMfForce(*this, fz, kappa, mu_max, stiffness_scale);
}

}  // namespace motomu
