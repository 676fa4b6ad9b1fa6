#pragma once
/// @file estimator_options.hpp
/// The options every friction estimator shares (prior, noise, bounds, plausibility limits,
/// degraded operation, load policy and sub-steps), and the tables of numeric option keys with
/// their valid ranges: one source of truth for the config reader (which rejects a value
/// outside the range, naming file, line and key), for `validate()` of options built in code,
/// and for tools that search the options (a tuner reads the bounds and the scale from here).
/// No YAML here: the reader is estimator_options_reader.hpp.

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "motomu/core/option_table.hpp"
#include "motomu/estimation/friction_model_settings.hpp"

namespace motomu {

/// Slip stiffness of the estimators' tyres (config key `slip_stiffness:`): the presumed K_x of
/// the .tir files as it is, or a scale k (K_x -> k K_x, one for both tyres or one per tyre)
/// estimated with mu_max as a slow random walk inside [min, max] (docs/ekf.md, "Slip
/// stiffness").
struct SlipStiffnessOptions {
  StiffnessMode mode = StiffnessMode::kFixed;  ///< `mode`: fixed | estimate
  bool per_tyre = false;  ///< `per_tyre`: k_1, k_2 (true) or one k for both tyres
  double sigma0 = 0.15;   ///< initial std of k (prior mean 1: the tyre as presumed)
  double q = 1e-5;        ///< 1/s, random walk of k (its std grows by sqrt(q t))
  double min = 0.5;       ///< lower bound of k (a true bound)
  double max = 1.6;       ///< upper bound of k
  /// std of k at or below which the stiffness counts as learned (Estimate::stiffness_learned)
  double learned_sigma = 0.03;
  /// k is updated only while the measured utilisation |a_x| / (g mu_max) is at or below this
  /// (the linear region of Fig. 1, where the force is k K_x kappa whatever mu_max); nearer the
  /// peak k is a consider state (joint EKF: per sample; MHE: per window, when any of its
  /// samples is beyond). 1 = always.
  double linear_utilisation = 0.5;

  /// Number of estimated scales: 0 (fixed), 1 (shared) or 2 (per tyre).
  int count() const { return mode == StiffnessMode::kFixed ? 0 : (per_tyre ? 2 : 1); }
  BoundedScale bounds() const { return {min, max}; }
};

/// The numeric keys of SlipStiffnessOptions with their ranges (keys relative to
/// `slip_stiffness:`).
const OptionTable<SlipStiffnessOptions>& slipStiffnessOptionTable();

/// A sensor or road error that an estimator takes as its nominal value (fixed) or estimates as
/// a slow random walk with prior mean at the nominal value (config keys `ax_offset:`, `grade:`,
/// `radius_scale:`, `torque_scale:`; docs/ekf.md, "Sensor and road errors"):
///   ax_offset b:      a_x,measured = dv_x/dt + gamma + b   (zero-g offset + g sin(mounting pitch)), nominal 0
///   grade gamma:      dv_x/dt = (F_x1 + F_x2 - F_res)/m - gamma   (gamma = g sin(road grade)), nominal 0
///   radius_scale rho: the rear rolling radius r_2 -> rho r_2 relative to the front, nominal 1
///   torque_scale c_i: the torque at wheel i = c_i x the logged T_i (one per wheel), nominal 1
/// With d/dt of each = w, E[w w] = q. The loads are computed from a_x - b.
struct ErrorStateOptions {
  /// `learn_below` that means always (the utilisation never gets there: a_x <= 50 m/s^2,
  /// mu_max >= 0.05).
  static constexpr double kAlwaysLearnt = 1e3;
  AxOffsetMode mode = AxOffsetMode::kFixed;  ///< `mode`: fixed | estimate
  double sigma0 = 0.3;                       ///< initial std (prior mean: the nominal value)
  double q = 1e-4;                           ///< spectral density of the random walk, unit^2 / s
  /// Joint EKF only, in [0.01, 1e3]: the state is updated only while the utilisation
  /// |a_x| / (g mu_hat) is at most this (a consider state otherwise, as the stiffness outside
  /// linear_utilisation): an error seen best in free rolling and light riding is not traded
  /// against mu_max near the peak. kAlwaysLearnt (default): always. The MHE refuses another
  /// value.
  double learn_below = kAlwaysLearnt;
};

/// The accelerometer offset's options (m/s^2; prior std 0.3, q 1e-4 (m/s^2)^2/s).
using AxOffsetOptions = ErrorStateOptions;

/// The numeric keys of an ErrorStateOptions block with their ranges (keys relative to the
/// block: `sigma0`, `q`).
const OptionTable<ErrorStateOptions>& errorStateOptionTable();
/// The numeric keys of every sensor and road error block, prefixed with the block's key
/// (`ax_offset.sigma0`, ..., `torque_scale.q`), for the estimators' option lists.
std::vector<NumericOption> errorStateNumericOptions();
/// The same table (the accelerometer offset's block).
inline const OptionTable<AxOffsetOptions>& axOffsetOptionTable() { return errorStateOptionTable(); }

/// The options the EKFs and the MHE share (same keys, same meaning, same ranges). Each
/// estimator's options struct derives from it and sets its own defaults (docs/ekf.md,
/// docs/mhe.md); the values here are the common ones.
struct EstimatorOptions {
  // --- Prior of the first state (v_x and omega_i start from the wheel speeds) --------------
  double mu0 = 1.0;           ///< initial mu_max
  double mu_sigma0 = 0.4;     ///< initial std of mu_max
  double vx_sigma0 = 0.5;     ///< m/s, initial std of v_x
  double omega_sigma0 = 1.0;  ///< rad/s, initial std of omega_i

  // --- Process noise: continuous-time spectral densities, Q = diag(q) dt ------------------
  double q_vx = 0.0005;  ///< (m/s)^2 / s
  double q_omega = 2.0;  ///< (rad/s)^2 / s
  double q_mu = 0.005;   ///< 1 / s, random walk of mu_max

  // --- Measurement noise (standard deviations) ---------------------------------------------
  double sigma_ax = 0.05;     ///< m/s^2
  double sigma_omega1 = 0.3;  ///< rad/s
  double sigma_omega2 = 0.3;  ///< rad/s

  // --- Bounds of mu_max --------------------------------------------------------------------
  double mu_lower = 0.05;  ///< lower bound of the estimate mu_max
  double mu_upper = 1.6;   ///< upper bound of the estimate mu_max

  // --- Plausibility: beyond these a value is an outlier (gated), whatever the filter says ---
  double ax_limit = 50.0;        ///< m/s^2, |a_x|
  double omega_limit = 500.0;    ///< rad/s, |omega_i|
  double torque_limit = 5000.0;  ///< N m; |T_i| beyond it (or non-finite): last valid T_i held

  // --- Degraded operation ------------------------------------------------------------------
  double v_hold = 2.0;    ///< m/s; below it mu_max is held (standstill)
  double max_gap = 0.05;  ///< s; a longer sample gap restarts the motion states

  // --- Load policy and discretisation of the friction model --------------------------------
  LoadLaw loads = LoadLaw::kAcceleration;  ///< config key `loads`: acceleration | ground-force
  double load_floor = 0.05;                ///< each F_zi >= load_floor m g
  double stiffness_limit = 2.0;            ///< max h lambda per RK4 sub-step (limit 2.785)
  int max_substeps = 16;                   ///< cap of the RK4 sub-steps per interval

  // --- Slip stiffness ----------------------------------------------------------------------
  SlipStiffnessOptions slip_stiffness;  ///< `slip_stiffness: {mode, per_tyre, sigma0, q, ...}`

  // --- Sensor and road errors (ErrorStateOptions) ------------------------------------------
  AxOffsetOptions ax_offset;  ///< `ax_offset: {mode, sigma0, q}`, m/s^2
  /// `grade: {mode, sigma0, q}`: gamma = g sin(grade), m/s^2 (0.5: about 5 %)
  ErrorStateOptions grade{AxOffsetMode::kFixed, 0.5, 1e-2};
  /// `radius_scale: {mode, sigma0, q}`: rear rolling radius relative to the front
  ErrorStateOptions radius_scale{AxOffsetMode::kFixed, 0.02, 1e-8};
  /// `torque_scale: {mode, sigma0, q}`: wheel torque / logged torque, both wheels
  ErrorStateOptions torque_scale{AxOffsetMode::kFixed, 0.15, 1e-6};

  /// Whether an error beyond the accelerometer offset (grade, radius scale, torque scales) is
  /// estimated.
  bool estimatesErrorsBeyondOffset() const {
    return grade.mode == AxOffsetMode::kEstimate || radius_scale.mode == AxOffsetMode::kEstimate ||
           torque_scale.mode == AxOffsetMode::kEstimate;
  }
  /// Whether any sensor or road error (the offset included) is estimated.
  bool estimatesAnyError() const {
    return ax_offset.mode == AxOffsetMode::kEstimate || estimatesErrorsBeyondOffset();
  }
  /// The option block of sensor or road error i in the order of the shared model's theta from
  /// theta::kAxOffset on (0 b, 1 gamma, 2 rho, 3 c_1, 4 c_2; both torque scales share
  /// `torque_scale`).
  const ErrorStateOptions& errorOptions(int i) const {
    switch (i) {
      case 0:
        return ax_offset;
      case 1:
        return grade;
      case 2:
        return radius_scale;
      default:
        return torque_scale;
    }
  }

  /// The friction model's load policy and discretisation from these options.
  FrictionModelSettings modelSettings() const {
    FrictionModelSettings s;
    s.loads = loads;
    s.load_floor = load_floor;
    s.stiffness_limit = stiffness_limit;
    s.max_substeps = max_substeps;
    return s;
  }
};

/// The sensor and road error blocks of `o` with their config keys, in the order of the
/// estimators' error states: ax_offset, grade, radius_scale, torque_scale.
std::array<std::pair<const char*, ErrorStateOptions*>, 4> errorStateBlocks(EstimatorOptions& o);
std::array<std::pair<const char*, const ErrorStateOptions*>, 4> errorStateBlocks(
    const EstimatorOptions& o);

/// The numeric keys of EstimatorOptions with their ranges.
const OptionTable<EstimatorOptions>& estimatorOptionTable();

/// The first violated rule of the shared options: a value outside its range, then
/// mu_lower < mu_upper, mu0 in [mu_lower, mu_upper], and for the slip stiffness
/// min < 1 < max (the prior k = 1 strictly inside the bounds).
std::optional<OptionViolation> checkEstimatorOptions(const EstimatorOptions& o);

/// Throws InputError for a violation found by an estimator's checks (key as "options.KEY";
/// no file: options built in code).
[[noreturn]] void throwOptionViolation(const OptionViolation& v);

}  // namespace motomu
