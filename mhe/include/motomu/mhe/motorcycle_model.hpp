#pragma once
/// @file motorcycle_model.hpp
/// The MHE's process and measurement model (a Model for WindowNlp / MovingHorizon) on the
/// estimators' shared friction model (estimation/friction_model.hpp: derivative, load policy,
/// frozen tyres, sub-step rule, RK4), one mu_max for both tyres as the EKF (Klinger et al.,
/// Fig. 2):
///   m dv_x/dt = F_x1 + F_x2 - F_res(v_x),   I_i domega_i/dt = T_i - r_i F_xi,
///   F_xi = F_x(F_zi, kappa_i, mu_max),       F_zi from the interval's measured a_x by the load
///   policy (default: the ground force m a_x + aerodynamic drag, loadsFromGroundForce).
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
/// between windows (through the arrival cost). NK slip stiffness scales (0: the presumed K_x;
/// 1: one k for both tyres; 2: k_1, k_2; K_x -> k K_x in the shared model) follow as
/// window-constant parameters p = [(mu), k...] with true NLP bounds [min, max] and the random
/// walk q between windows (arrival cost). With E = kAll the sensor and road errors of the shared
/// model (b, gamma, rho, c_1, c_2) follow as window parameters with true bounds and their random
/// walks; the a_x residual is then a_x - (dv_x/dt + gamma + b).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/estimator_options.hpp"
#include "motomu/estimation/friction_model.hpp"
#include "motomu/mhe/nlp.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu::mhe {

/// The MHE's defaults of the shared estimator options (tuned on paper_sawtooth, docs/mhe.md).
inline EstimatorOptions mheDefaults() {
  EstimatorOptions o;
  o.sigma_ax = 0.3;  // sensor noise plus model mismatch
  o.sigma_omega1 = o.sigma_omega2 = 0.3;
  o.q_vx = 0.05;
  o.q_omega = 1.0;
  o.q_mu = 0.01;
  o.ax_limit = 30.0;
  o.loads = LoadLaw::kGroundForce;
  return o;
}

/// What the MHE model takes from the options: noise, bounds, load policy and sub-steps
/// (the shared block) and the NLP's lower bound of v_x.
struct MotorcycleModelSettings {
  EstimatorOptions shared = mheDefaults();
  double vx_min = 0.1;  ///< m/s, lower bound of v_x (a true NLP bound)
};

/// Data of one sample inside an interval.
struct MheSample {
  double h = 1e-3;                                       ///< s, time to the next sample
  double t1 = 0.0, t2 = 0.0;                             ///< torques held over [t_j, t_j + h)
  double ax = std::numeric_limits<double>::quiet_NaN();  ///< NaN = not measured
  double omega1 = std::numeric_limits<double>::quiet_NaN();
  double omega2 = std::numeric_limits<double>::quiet_NaN();
  int substeps = 1;  ///< RK4 sub-steps over h (fixed when the interval is built)
  /// Loads over [t_j, t_j + h) and the tyres with K_x frozen at them (frozenAtLoad), from this
  /// sample's a_x (the last finite one before it when missing), fixed when the interval is
  /// built. Per sample, as in the EKF: an interval that holds a torque reversal would otherwise
  /// run both halves at the loads of its mean a_x.
  OperatingPoint op;
};

/// One interval between two window nodes.
struct MheInterval {
  std::vector<MheSample> samples;  ///< each with its own operating point (MheSample::op)
  double duration = 0.0;           ///< s, sum of h
  int residual_count = 0;          ///< finite measurements in the interval
};

/// Whether the MHE's window parameters include the sensor and road errors of the shared model.
enum class MheErrors {
  kNone,  ///< the errors at their nominal values
  /// b, gamma, rho, c_1, c_2 as window parameters after the stiffness scales (those whose
  /// option is `fixed`: known constants at the nominal value, MovingHorizon::setKnownParameters)
  kAll
};

template <bool RandomWalk, int NK = 0, MheErrors E = MheErrors::kNone>
class MotorcycleMheModel {
 public:
  static_assert(NK >= 0 && NK <= 2, "0, 1 or 2 stiffness scales");
  static constexpr int kStates = RandomWalk ? 4 : 3;
  static constexpr int kStiffnessScales = NK;
  static constexpr int kErrors = E == MheErrors::kAll ? theta::kErrorCount : 0;
  static constexpr int kParams = (RandomWalk ? 0 : 1) + NK + kErrors;
  static constexpr int kMuIndex = 3;  ///< in x (random walk) or index 0 of p (constant)
  static constexpr int kStiffnessParam = RandomWalk ? 0 : 1;  ///< first k in p
  static constexpr int kErrorParam = kStiffnessParam + NK;    ///< b, the first error in p
  using Interval = MheInterval;
  template <class T>
  using VecX = Eigen::Matrix<T, kStates, 1>;
  template <class T>
  using VecP = Eigen::Matrix<T, kParams, 1>;

  MotorcycleMheModel(const EstimatorModel& model, const MotorcycleModelSettings& settings)
      : friction_(model, settings.shared.modelSettings()), s_(settings) {}

  const EstimatorModel& estimatorModel() const { return friction_.estimatorModel(); }
  const FrictionModel& friction() const { return friction_; }
  const MotorcycleModelSettings& settings() const { return s_; }

  /// Builds an interval from its samples: each sample's loads from its a_x (the last finite
  /// one before it, `ax_fallback` before the first), and its sub-steps from the slip-mode rate
  /// at those loads, speed `vx_guess` and the stiffness scales k_1, k_2 (the current estimate).
  /// The loads use a_x - ax_offset (the current estimate of b: the specific force).
  MheInterval makeInterval(std::vector<MheSample> samples, double vx_guess, double ax_fallback,
                           double k_front = 1.0, double k_rear = 1.0,
                           double ax_offset = 0.0) const {
    MheInterval d;
    double ax = ax_fallback;
    for (MheSample& s : samples) {
      if (std::isfinite(s.ax)) ax = s.ax;
      d.residual_count += std::isfinite(s.ax) + std::isfinite(s.omega1) + std::isfinite(s.omega2);
      d.duration += s.h;
      s.op = friction_.operatingPoint(ax - ax_offset, vx_guess);
      s.substeps = friction_.substeps(s.h, friction_.slipRate(s.op, vx_guess, k_front, k_rear));
    }
    d.samples = std::move(samples);
    return d;
  }

  int residualCount(const Interval& d) const { return d.residual_count; }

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
    ModelParameters<T> theta;
    if constexpr (NK == 0) {
      theta = modelParameters<T>(mu);
    } else if constexpr (NK == 1) {
      theta = modelParameters<T>(mu, p(kStiffnessParam), p(kStiffnessParam));
    } else {
      theta = modelParameters<T>(mu, p(kStiffnessParam), p(kStiffnessParam + 1));
    }
    for (int i = 0; i < kErrors; ++i) theta(theta::kAxOffset + i) = p(kErrorParam + i);
    if (has_known_) {  // setKnownTheta(): the entries that are not estimated here
      if constexpr (NK == 0) {
        theta(theta::kStiffnessFront) = T(known_(theta::kStiffnessFront));
        theta(theta::kStiffnessRear) = T(known_(theta::kStiffnessRear));
      }
      for (int i = 0; i < theta::kErrorCount; ++i) {
        if (i >= kErrors || errorOptions(i).mode != AxOffsetMode::kEstimate)
          theta(theta::kAxOffset + i) = T(known_(theta::kAxOffset + i));
      }
    }
    const EstimatorOptions& o = s_.shared;
    const T inv_ax(1.0 / o.sigma_ax), inv_w1(1.0 / o.sigma_omega1), inv_w2(1.0 / o.sigma_omega2);
    int r = 0;
    for (const MheSample& m : d.samples) {
      const WheelTorques u{m.t1, m.t2};
      const PlantState<T> k1 = friction_.derivative<T>(s, theta, u, m.op);
      // a_x = dv_x/dt + gamma + b (FrictionModel::measurement from the stage RK4 needs anyway)
      if (std::isfinite(m.ax)) {
        res[r++] = (T(m.ax) - (k1(kVx) + theta(theta::kGrade) + theta(theta::kAxOffset))) * inv_ax;
      }
      if (std::isfinite(m.omega1)) res[r++] = (T(m.omega1) - s(kOmega1)) * inv_w1;
      if (std::isfinite(m.omega2)) res[r++] = (T(m.omega2) - s(kOmega2)) * inv_w2;
      s = friction_.step<T>(s, theta, u, m.op, m.h, m.substeps, &k1);
    }
    next->template head<3>() = s;
    if constexpr (RandomWalk) (*next)(kMuIndex) = mu;
  }

  /// std of the process noise over the interval: sqrt(q dt).
  Eigen::Matrix<double, kStates, 1> processSigma(const Interval& d) const {
    const double dt = std::max(d.duration, 1e-6);
    Eigen::Matrix<double, kStates, 1> s;
    s(kVx) = std::sqrt(s_.shared.q_vx * dt);
    s(kOmega1) = s(kOmega2) = std::sqrt(s_.shared.q_omega * dt);
    if constexpr (RandomWalk) s(kMuIndex) = std::sqrt(s_.shared.q_mu * dt);
    return s;
  }
  /// Random walk of the window-constant parameters between windows: sqrt(q_mu dt) for mu,
  /// sqrt(q dt) for each k.
  Eigen::Matrix<double, kParams, 1> parameterSigma(const Interval& d) const {
    Eigen::Matrix<double, kParams, 1> s;
    const double dt = std::max(d.duration, 1e-6);
    if constexpr (!RandomWalk) s(0) = std::sqrt(s_.shared.q_mu * dt);
    for (int i = 0; i < NK; ++i)
      s(kStiffnessParam + i) = std::sqrt(s_.shared.slip_stiffness.q * dt);
    for (int i = 0; i < kErrors; ++i) {
      const ErrorStateOptions& e = errorOptions(i);
      s(kErrorParam + i) = e.mode == AxOffsetMode::kEstimate ? std::sqrt(e.q * dt) : 0.0;
    }
    return s;
  }
  /// Known values of the theta entries this model does not estimate (the stiffness scales
  /// when NK = 0, the errors that are not window parameters or whose option is fixed), e.g. a
  /// slow estimator's; mu_max and the estimated entries are ignored. Default: nominal.
  void setKnownTheta(const ModelParameters<double>& known) {
    known_ = known;
    has_known_ = true;
  }
  const ModelParameters<double>& knownTheta() const { return known_; }
  /// The option block of error i (b, gamma, rho, c_1, c_2; both torque scales share one).
  const ErrorStateOptions& errorOptions(int i) const { return s_.shared.errorOptions(i); }
  /// Which parameters are known constants: the errors whose option is fixed.
  std::array<bool, static_cast<std::size_t>(kParams)> knownParameters() const {
    std::array<bool, static_cast<std::size_t>(kParams)> known{};
    for (int i = 0; i < kErrors; ++i)
      known[static_cast<std::size_t>(kErrorParam + i)] =
          errorOptions(i).mode != AxOffsetMode::kEstimate;
    return known;
  }
  Eigen::Matrix<double, kStates, 1> stateLower() const {
    Eigen::Matrix<double, kStates, 1> lo;
    lo(kVx) = s_.vx_min;
    lo(kOmega1) = lo(kOmega2) = 0.0;  // the brake cannot spin a wheel backwards
    if constexpr (RandomWalk) lo(kMuIndex) = s_.shared.mu_lower;
    return lo;
  }
  Eigen::Matrix<double, kStates, 1> stateUpper() const {
    Eigen::Matrix<double, kStates, 1> hi = Eigen::Matrix<double, kStates, 1>::Constant(kNoBound);
    if constexpr (RandomWalk) hi(kMuIndex) = s_.shared.mu_upper;
    return hi;
  }
  Eigen::Matrix<double, kParams, 1> paramLower() const {
    Eigen::Matrix<double, kParams, 1> lo;
    if constexpr (!RandomWalk) lo(0) = s_.shared.mu_lower;
    for (int i = 0; i < NK; ++i) lo(kStiffnessParam + i) = s_.shared.slip_stiffness.min;
    for (int i = 0; i < kErrors; ++i) lo(kErrorParam + i) = errorBounds(i).first;
    return lo;
  }
  Eigen::Matrix<double, kParams, 1> paramUpper() const {
    Eigen::Matrix<double, kParams, 1> hi;
    if constexpr (!RandomWalk) hi(0) = s_.shared.mu_upper;
    for (int i = 0; i < NK; ++i) hi(kStiffnessParam + i) = s_.shared.slip_stiffness.max;
    for (int i = 0; i < kErrors; ++i) hi(kErrorParam + i) = errorBounds(i).second;
    return hi;
  }
  /// True bounds of error i: b in +-5 m/s^2, gamma in +-3 m/s^2 (about 30 %), rho in
  /// [0.8, 1.2], c_i in [0.3, 3].
  static std::pair<double, double> errorBounds(int i) {
    switch (theta::kAxOffset + i) {
      case theta::kAxOffset:
        return {-5.0, 5.0};
      case theta::kGrade:
        return {-3.0, 3.0};
      case theta::kRadiusScale:
        return {0.8, 1.2};
      default:
        return {0.3, 3.0};
    }
  }

 private:
  FrictionModel friction_;
  MotorcycleModelSettings s_;
  ModelParameters<double> known_ = modelParameters<double>(1.0);
  bool has_known_ = false;
};

}  // namespace motomu::mhe
