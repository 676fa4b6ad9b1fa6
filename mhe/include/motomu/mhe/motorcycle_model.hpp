#pragma once
/// @file motorcycle_model.hpp
/// The MHE's process and measurement model (a Model for WindowNlp / MovingHorizon): the shared
/// planar three-DOF motorcycle (motorcycle.hpp) with the simplified Magic Formula (tyre.hpp)
/// and one mu_max for both tyres, as the EKF (Klinger et al., Fig. 2):
///   m dv_x/dt = F_x1 + F_x2 - F_res(v_x),   I_i domega_i/dt = T_i - r_i F_xi,
///   F_xi = F_x(F_zi, kappa_i, mu_max),       F_zi from the measured a_x (loadsFromAcceleration).
///
/// One MHE interval covers the 1 kHz samples j between two window nodes. None is dropped: the
/// state is integrated from sample to sample by classic RK4 with sample j's torques held over
/// [t_j, t_{j+1}) (sub-steps from the fast slip mode), and every sample contributes its own
/// whitened residuals against the model state at t_j:
///   e_ax = (a_x,j - dv_x/dt(s_j, T_j)) / sigma_ax,   e_wi = (omega_i,j - omega_i(s_j)) / sigma_w.
/// The loads of the interval are those of the interval's mean measured a_x (less noise than
/// per-sample loads; the torque ramps are slow compared with an interval).
///
/// mu_max is either a node state with a random walk (RandomWalk = true: x = [v_x, w1, w2, mu])
/// or one window-constant parameter (x = [v_x, w1, w2], p = [mu]) whose random walk acts only
/// between windows (through the arrival cost).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "motomu/mhe/nlp.hpp"
#include "motomu/models/estimator_factory.hpp"
#include "motomu/models/motorcycle.hpp"
#include "motomu/models/tyre.hpp"

namespace motomu::mhe {

/// Noise, bounds and discretisation of the MHE model.
struct MotorcycleModelSettings {
  double sigma_ax = 0.3;     ///< m/s^2, measurement std (sensor + model mismatch)
  double sigma_omega = 0.3;  ///< rad/s
  double q_vx = 0.05;        ///< (m/s)^2/s, process noise density of v_x
  double q_omega = 1.0;      ///< (rad/s)^2/s, of omega_i
  double q_mu = 0.01;        ///< 1/s, random walk density of mu_max
  double vx_min = 0.1;       ///< m/s, lower bound of v_x (a true NLP bound)
  double mu_min = 0.05;      ///< bounds of mu_max
  double mu_max = 1.6;
  double stiffness_limit = 2.0;  ///< max h lambda of one RK4 sub-step (stable below 2.785)
  int max_substeps = 16;         ///< cap of the sub-steps per sample
  double load_floor = 0.05;      ///< each F_zi >= load_floor m g (lift-off is not modelled)
  /// Loads from the measured a_x alone (loadsFromAcceleration, as the paper's EKF), or from
  /// the ground force S = m a_x + F_aero(v_x) (loadsFromGroundForce: the aerodynamic drag
  /// acts at the c.g. height and transfers load, as in the plant).
  bool ground_force_loads = true;
};

/// Data of one sample inside an interval.
struct MheSample {
  double h = 1e-3;                                       ///< s, time to the next sample
  double t1 = 0.0, t2 = 0.0;                             ///< torques held over [t_j, t_j + h)
  double ax = std::numeric_limits<double>::quiet_NaN();  ///< NaN = not measured
  double omega1 = std::numeric_limits<double>::quiet_NaN();
  double omega2 = std::numeric_limits<double>::quiet_NaN();
  int substeps = 1;  ///< RK4 sub-steps over h (fixed when the interval is built)
};

/// One interval between two window nodes.
struct MheInterval {
  std::vector<MheSample> samples;
  double fz1 = 0.0, fz2 = 0.0;  ///< N, loads of the interval
  /// The estimator's tyres with K_x(F_zi) of this interval's load frozen (proportional law
  /// with kx1 = K_x(F_zi) / (F_zi LKX)): the same force as the full law at this load, without
  /// evaluating exp() in every right-hand side.
  SimplifiedMf front, rear;
  double duration = 0.0;   ///< s, sum of h
  int residual_count = 0;  ///< finite measurements in the interval
};

template <bool RandomWalk>
class MotorcycleMheModel {
 public:
  static constexpr int kStates = RandomWalk ? 4 : 3;
  static constexpr int kParams = RandomWalk ? 0 : 1;
  static constexpr int kMuIndex = 3;  ///< in x (random walk) or index 0 of p (constant)
  using Interval = MheInterval;
  template <class T>
  using VecX = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using VecP = Eigen::Matrix<T, kParams, 1>;

  MotorcycleMheModel(const EstimatorModel& model, const MotorcycleModelSettings& settings)
      : model_(model), s_(settings) {}

  const EstimatorModel& estimatorModel() const { return model_; }
  const MotorcycleModelSettings& settings() const { return s_; }

  /// Builds an interval from its samples: loads from the mean finite a_x (or `ax_fallback`),
  /// sub-steps from the slip-mode rate at speed `vx_guess`.
  MheInterval makeInterval(std::vector<MheSample> samples, double vx_guess,
                           double ax_fallback) const {
    MheInterval d;
    double sum = 0.0;
    int n = 0;
    for (const MheSample& s : samples) {
      if (std::isfinite(s.ax)) sum += s.ax, ++n;
      d.residual_count += std::isfinite(s.ax) + std::isfinite(s.omega1) + std::isfinite(s.omega2);
      d.duration += s.h;
    }
    const WheelLoads<double> fz = loads(n > 0 ? sum / n : ax_fallback, vx_guess);
    d.fz1 = fz.front, d.fz2 = fz.rear;
    d.front = frozen(model_.front, d.fz1);
    d.rear = frozen(model_.rear, d.fz2);
    for (MheSample& s : samples) s.substeps = substeps(s.h, vx_guess, d.fz1, d.fz2);
    d.samples = std::move(samples);
    return d;
  }

  /// Quasi-static loads with the floor load_floor m g on each wheel.
  WheelLoads<double> loads(double ax, double vx) const {
    const BikeParameters& b = model_.bike;
    WheelLoads<double> fz;
    if (s_.ground_force_loads) {
      // S = F_x1 + F_x2 - F_roll = m a_x + 1/2 rho C_d A v|v|
      const double aero = 0.5 * b.air_density * b.drag_area * vx * std::abs(vx);
      fz = loadsFromGroundForce(b, b.mass * ax + aero);
    } else {
      fz = loadsFromAcceleration(b, ax);
    }
    const double floor = s_.load_floor * b.mass * b.gravity;
    const double total = b.mass * b.gravity;
    fz.front = std::clamp(fz.front, floor, total - floor);
    fz.rear = std::clamp(fz.rear, floor, total - floor);
    return fz;
  }

  /// RK4 sub-steps over h so that h_sub lambda_i <= stiffness_limit for both wheels, where
  /// lambda_i = r_i^2 K_x(F_zi) / (I_i max(|v_x|, v_min)) bounds the slip mode.
  int substeps(double h, double vx, double fz1, double fz2) const {
    const BikeParameters& b = model_.bike;
    const double v = std::max(std::abs(vx), model_.v_min);
    const double l1 = b.radius_front * b.radius_front *
                      std::max(model_.front.slipStiffness(fz1), 0.0) / (b.inertia_front * v);
    const double l2 = b.radius_rear * b.radius_rear *
                      std::max(model_.rear.slipStiffness(fz2), 0.0) / (b.inertia_rear * v);
    const double n = std::ceil(h * std::max(l1, l2) / s_.stiffness_limit);
    if (!(n > 1.0)) return 1;
    return n >= s_.max_substeps ? s_.max_substeps : static_cast<int>(n);
  }

  int residualCount(const Interval& d) const { return d.residual_count; }

  /// Continuous-time right-hand side of [v_x, w1, w2] (shared planarDynamics) with the
  /// interval's tyres and loads.
  template <class T>
  PlantState<T> derivative(const PlantState<T>& s, const T& mu, double t1, double t2,
                           const Interval& d) const {
    const auto fx1 = [&](const T& fz, const T& k) { return d.front.fx(fz, k, mu); };
    const auto fx2 = [&](const T& fz, const T& k) { return d.rear.fx(fz, k, mu); };
    return planarDynamics<T>(model_.bike, s, T(t1), T(t2), T(d.fz1), T(d.fz2), fx1, fx2,
                             model_.v_min);
  }

  /// `tyre` with its slip stiffness at load fz frozen into the proportional law.
  static SimplifiedMf frozen(const SimplifiedMf& tyre, double fz) {
    SimplifiedMf f = tyre;
    const double k = tyre.slipStiffness(fz);
    f.stiffness_law = SlipStiffnessLaw::kProportional;
    f.kx1 = k / (fz * tyre.lkx);
    return f;
  }

  /// x_next = F(x, p; d) and the whitened residuals of every measurement in d.
  template <class T>
  void evaluate(const VecX<T>& x, const VecP<T>& p, const Interval& d, VecX<T>* next,
                T* res) const {
    T mu;
    if constexpr (RandomWalk) {
      mu = x(kMuIndex);
    } else {
      mu = p(0);
    }
    PlantState<T> s = x.template head<3>();
    const T inv_ax(1.0 / s_.sigma_ax), inv_w(1.0 / s_.sigma_omega);
    int r = 0;
    for (const MheSample& m : d.samples) {
      PlantState<T> k1 = derivative<T>(s, mu, m.t1, m.t2, d);
      if (std::isfinite(m.ax)) res[r++] = (T(m.ax) - k1(kVx)) * inv_ax;
      if (std::isfinite(m.omega1)) res[r++] = (T(m.omega1) - s(kOmega1)) * inv_w;
      if (std::isfinite(m.omega2)) res[r++] = (T(m.omega2) - s(kOmega2)) * inv_w;
      const double h = m.h / m.substeps;
      for (int i = 0; i < m.substeps; ++i) {
        if (i > 0) k1 = derivative<T>(s, mu, m.t1, m.t2, d);
        const PlantState<T> k2 =
            derivative<T>(PlantState<T>(s + T(0.5 * h) * k1), mu, m.t1, m.t2, d);
        const PlantState<T> k3 =
            derivative<T>(PlantState<T>(s + T(0.5 * h) * k2), mu, m.t1, m.t2, d);
        const PlantState<T> k4 = derivative<T>(PlantState<T>(s + T(h) * k3), mu, m.t1, m.t2, d);
        // s_{i+1} = s_i + h/6 (k1 + 2 k2 + 2 k3 + k4)
        s += T(h / 6.0) * (k1 + T(2.0) * k2 + T(2.0) * k3 + k4);
      }
    }
    next->template head<3>() = s;
    if constexpr (RandomWalk) (*next)(kMuIndex) = mu;
  }

  /// std of the process noise over the interval: sqrt(q dt).
  Eigen::Matrix<double, kStates, 1> processSigma(const Interval& d) const {
    const double dt = std::max(d.duration, 1e-6);
    Eigen::Matrix<double, kStates, 1> s;
    s(kVx) = std::sqrt(s_.q_vx * dt);
    s(kOmega1) = s(kOmega2) = std::sqrt(s_.q_omega * dt);
    if constexpr (RandomWalk) s(kMuIndex) = std::sqrt(s_.q_mu * dt);
    return s;
  }
  /// Random walk of the window-constant mu between windows: sqrt(q_mu dt).
  Eigen::Matrix<double, kParams, 1> parameterSigma(const Interval& d) const {
    Eigen::Matrix<double, kParams, 1> s;
    if constexpr (!RandomWalk) s(0) = std::sqrt(s_.q_mu * std::max(d.duration, 1e-6));
    return s;
  }
  Eigen::Matrix<double, kStates, 1> stateLower() const {
    Eigen::Matrix<double, kStates, 1> lo;
    lo(kVx) = s_.vx_min;
    lo(kOmega1) = lo(kOmega2) = 0.0;  // the brake cannot spin a wheel backwards
    if constexpr (RandomWalk) lo(kMuIndex) = s_.mu_min;
    return lo;
  }
  Eigen::Matrix<double, kStates, 1> stateUpper() const {
    Eigen::Matrix<double, kStates, 1> hi = Eigen::Matrix<double, kStates, 1>::Constant(kNoBound);
    if constexpr (RandomWalk) hi(kMuIndex) = s_.mu_max;
    return hi;
  }
  Eigen::Matrix<double, kParams, 1> paramLower() const {
    return Eigen::Matrix<double, kParams, 1>::Constant(s_.mu_min);
  }
  Eigen::Matrix<double, kParams, 1> paramUpper() const {
    return Eigen::Matrix<double, kParams, 1>::Constant(s_.mu_max);
  }

 private:
  EstimatorModel model_;
  MotorcycleModelSettings s_;
};

}  // namespace motomu::mhe
