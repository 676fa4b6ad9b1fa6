#pragma once
/// @file ekf_core.hpp
/// A generic discrete-time extended Kalman filter step, templated on the model, so the same code
/// runs the friction estimators and the linear-model oracle test.
///
/// Reference: D. Simon, *Optimal State Estimation*, Wiley 2006, ch. 13.2 (discrete-time EKF,
/// eqs. 13.47-13.49) with the Joseph-form covariance update of eq. 5.19.
///
/// A model provides
/// @code
///   static constexpr int kStates, kMeasurements;   using Input = ...;
///   template <class T> Eigen::Matrix<T, kStates, 1> transition(
///       const Eigen::Matrix<T, kStates, 1>& x, const Input& u) const;       // x_k = f(x_{k-1}, u)
///   template <class T> Eigen::Matrix<T, kMeasurements, 1> measurement(
///       const Eigen::Matrix<T, kStates, 1>& x, const Input& u) const;       // y_k = h(x_k, u)
/// @endcode
/// Both are evaluated with double and with Eigen::AutoDiffScalar, so F = df/dx and H = dh/dx are
/// exact Jacobians of the very functions the filter propagates. Fixed-size types throughout;
/// a step allocates nothing on the heap.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "motomu/core/autodiff.hpp"
#include "motomu/core/covariance.hpp"

namespace motomu::ekf {

/// Value g(x) and exact Jacobian dg/dx of a vector function given as a generic callable
/// g(const Eigen::Matrix<T, N, 1>&) -> Eigen::Matrix<T, M, 1>, by forward-mode AD.
template <int N, int M, class Fn>
void valueAndJacobian(const Fn& g, const Eigen::Matrix<double, N, 1>& x,
                      Eigen::Matrix<double, M, 1>* value, Eigen::Matrix<double, M, N>* jacobian) {
  using Ad = AdScalar<N>;
  Eigen::Matrix<Ad, N, 1> xa;
  for (int i = 0; i < N; ++i) xa(i) = Ad(x(i), N, i);
  const Eigen::Matrix<Ad, M, 1> ya = g(xa);
  for (int r = 0; r < M; ++r) {
    (*value)(r) = ya(r).value();
    jacobian->row(r) = ya(r).derivatives().transpose();
  }
}

/// What one measurement update did, channel by channel (bit i = measurement row i).
struct UpdateReport {
  unsigned used = 0;     ///< rows that entered the update
  unsigned missing = 0;  ///< NaN rows (not measured): dropped
  unsigned gated = 0;    ///< +-Inf rows or rows whose innovation failed the chi-square gate
  bool ok = true;        ///< false: innovation covariance not positive definite, nothing changed
};

inline int countBits(unsigned mask) {
  int n = 0;
  for (; mask; mask &= mask - 1) ++n;
  return n;
}

/// The EKF state (mean, covariance) and its predict/update steps.
template <class Model>
class ExtendedKalmanFilter {
 public:
  static constexpr int kN = Model::kStates;
  static constexpr int kM = Model::kMeasurements;
  static_assert(kM <= 32, "measurement masks are 32-bit");
  using State = Eigen::Matrix<double, kN, 1>;
  using Cov = Eigen::Matrix<double, kN, kN>;
  using Meas = Eigen::Matrix<double, kM, 1>;
  using MeasCov = Eigen::Matrix<double, kM, kM>;
  using Input = typename Model::Input;

  State x = State::Zero();
  Cov P = Cov::Identity();

  /// Prediction, Simon eq. 13.47:
  ///   x^-_k = f(x^+_{k-1}, u),   P^-_k = F P^+_{k-1} F^T + Q,   F = df/dx at x^+_{k-1}.
  void predict(const Model& model, const Input& u, const Cov& q) {
    State xn;
    Cov f;
    valueAndJacobian<kN, kN>([&](const auto& xs) { return model.transition(xs, u); }, x, &xn, &f);
    x = xn;
    P = f * P * f.transpose() + q;
    motomu::symmetrize(P);
  }

  /// Measurement update, Simon eqs. 13.49 / 5.19, on the rows that are measured and pass the gate:
  ///   S = H P^- H^T + R,   K = P^- H^T S^-1 (by LLT solve),   x^+ = x^- + K (y - h(x^-)),
  ///   P^+ = (I - K H) P^- (I - K H)^T + K R K^T   (Joseph form).
  /// A NaN entry of y drops that row (missing); a +-Inf entry, or a row whose normalised
  /// innovation nu_i^2 / S_ii exceeds `gate_chi2` (chi-square, 1 dof; <= 0 disables the test) is
  /// dropped and reported as gated. `gain_mask(i)` scales row i of K: 0 keeps state i unchanged
  /// (a "consider" state); the Joseph form stays the exact covariance for any such gain.
  /// Rows whose bit is set in `bypass_gate` skip the chi-square test (not the Inf test).
  UpdateReport update(const Model& model, const Input& u, const Meas& y, const MeasCov& r,
                      double gate_chi2, const State& gain_mask, unsigned bypass_gate = 0) {
    UpdateReport report;
    Meas yhat;
    Eigen::Matrix<double, kM, kN> h;
    valueAndJacobian<kN, kM>([&](const auto& xs) { return model.measurement(xs, u); }, x, &yhat,
                             &h);
    // H P and S = H P H^T + R of all rows once: the gate uses S_ii, the update the rows kept.
    const Eigen::Matrix<double, kM, kN> hp = h * P;
    const MeasCov s = hp * h.transpose() + r;
    // Rows that are measured, finite and inside the gate.
    int idx[kM];
    int m = 0;
    for (int i = 0; i < kM; ++i) {
      const unsigned bit = 1u << i;
      if (std::isnan(y(i))) {
        report.missing |= bit;
        continue;
      }
      if (!std::isfinite(y(i))) {
        report.gated |= bit;
        continue;
      }
      if (gate_chi2 > 0.0 && !(bypass_gate & bit)) {
        const double nu = y(i) - yhat(i);
        if (!(nu * nu <= gate_chi2 * s(i, i))) {
          report.gated |= bit;
          continue;
        }
      }
      report.used |= bit;
      idx[m++] = i;
    }
    if (m == 0) return report;

    // All rows: fixed-size types (the common case, faster); else the compacted rows in
    // dynamic-size types with a fixed maximum (no heap allocation either way).
    if (m == kM) {
      if (!correct<kM, kM>(h, hp, s, y - yhat, r, gain_mask)) {
        report.ok = false;
        report.used = 0;
      }
      return report;
    }
    Eigen::Matrix<double, Eigen::Dynamic, kN, 0, kM, kN> hs(m, kN), hps(m, kN);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kM, kM> rs(m, m), ss(m, m);
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kM, 1> nu(m);
    for (int a = 0; a < m; ++a) {
      hs.row(a) = h.row(idx[a]);
      hps.row(a) = hp.row(idx[a]);
      nu(a) = y(idx[a]) - yhat(idx[a]);
      for (int b = 0; b < m; ++b) {
        rs(a, b) = r(idx[a], idx[b]);
        ss(a, b) = s(idx[a], idx[b]);
      }
    }
    if (!correct<Eigen::Dynamic, kM>(hs, hps, ss, nu, rs, gain_mask)) {
      report.ok = false;
      report.used = 0;
    }
    return report;
  }

 private:
  /// The correction on the selected rows (R rows, at most MaxR) given H, H P and
  /// S = H P H^T + R of those rows: false if S is not positive definite.
  template <int R, int MaxR, class H, class Hp, class S, class Nu, class Rm>
  bool correct(const H& hs, const Hp& hp, const S& s, const Nu& nu, const Rm& rs,
               const State& gain_mask) {
    using RowsM = Eigen::Matrix<double, R, R, 0, MaxR, MaxR>;
    const Eigen::LLT<RowsM> llt(s);
    if (llt.info() != Eigen::Success) return false;
    // K^T = S^-1 H P (P and S symmetric): S = L L^T, forward then back substitution per
    // column of H P (a few rows: plain loops, cheaper than the general triangular solver).
    const RowsM& l = llt.matrixLLT();  // L in the lower triangle
    Eigen::Matrix<double, R, kN, 0, MaxR, kN> kt = hp;
    const int rows = static_cast<int>(kt.rows());
    for (int c = 0; c < kN; ++c) {
      for (int i = 0; i < rows; ++i) {
        double v = kt(i, c);
        for (int j = 0; j < i; ++j) v -= l(i, j) * kt(j, c);
        kt(i, c) = v / l(i, i);
      }
      for (int i = rows - 1; i >= 0; --i) {
        double v = kt(i, c);
        for (int j = i + 1; j < rows; ++j) v -= l(j, i) * kt(j, c);
        kt(i, c) = v / l(i, i);
      }
    }
    Eigen::Matrix<double, kN, R, 0, kN, MaxR> k = kt.transpose();
    for (int i = 0; i < kN; ++i) k.row(i) *= gain_mask(i);
    x += k * nu;
    josephUpdate(P, k, hs, rs);
    return true;
  }
};

}  // namespace motomu::ekf
