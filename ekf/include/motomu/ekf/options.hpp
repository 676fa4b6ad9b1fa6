#pragma once
/// @file options.hpp
/// Tuning options of the friction EKFs (`ekf-paper`, `ekf`). Every value has a default (the
/// shipped benchmarks/estimators/*.yaml repeat them) and is range-checked on load; `validate()`
/// checks the cross-field rules. docs/ekf.md explains each option.

#include <string>

#include "motomu/models/config.hpp"

namespace motomu::ekf {

struct EkfOptions {
  // --- Initial state and covariance -------------------------------------------------------
  double mu0 = 1.0;           ///< initial mu_max
  double mu_sigma0 = 0.4;     ///< initial std of mu_max
  double vx_sigma0 = 0.5;     ///< m/s, initial std of v_x (v_x starts from the wheel speeds)
  double omega_sigma0 = 1.0;  ///< rad/s, initial std of omega_i (starts from the measurement)

  // --- Process noise: continuous-time spectral densities, Q = diag(q) dt ------------------
  double q_vx = 0.0005;       ///< (m/s)^2 / s
  double q_omega = 2.0;       ///< (rad/s)^2 / s
  double q_mu = 0.005;        ///< 1 / s, random walk of mu_max
  double mu_sigma_max = 0.8;  ///< cap of the std of mu_max (row/column scaled, stays PD)

  // --- Measurement noise (standard deviations) ---------------------------------------------
  double sigma_ax = 0.05;     ///< m/s^2
  double sigma_omega1 = 0.3;  ///< rad/s
  double sigma_omega2 = 0.3;  ///< rad/s

  // --- Bounds and gate ---------------------------------------------------------------------
  double mu_min = 0.05;     ///< lower bound of mu_max (the mean is clamped, P kept)
  double mu_max = 1.6;      ///< upper bound of mu_max
  double gate_chi2 = 25.0;  ///< per-channel chi-square (1 dof) innovation gate; 0 = off
  /// After this many consecutive gate rejections a channel's next value bypasses the gate
  /// (a lost track, not an outlier); 0 = never.
  int gate_reset = 20;
  double ax_limit = 50.0;        ///< m/s^2; |a_x| beyond it is implausible (gated)
  double omega_limit = 500.0;    ///< rad/s; |omega_i| beyond it is implausible (gated)
  double torque_limit = 5000.0;  ///< N m; |T_i| beyond it (or non-finite) is rejected

  // --- Degraded operation ------------------------------------------------------------------
  double v_hold = 2.0;           ///< m/s; below it mu_max is held (standstill)
  double lock_slip = 0.5;        ///< measured |kappa_i| above it = locked/spinning wheel: hold
  bool hold_random_walk = true;  ///< keep the mu_max random walk running while held
  double max_gap = 0.05;         ///< s; a longer sample gap re-initialises the wheel states

  // --- Discretisation ----------------------------------------------------------------------
  double stiffness_limit = 2.0;  ///< max h lambda per RK4 sub-step (RK4 limit is 2.785)
  int max_substeps = 16;         ///< cap of the RK4 sub-steps per sample

  // --- ekf-paper only: structure switching -------------------------------------------------
  double torque_on = 5.0;   ///< N m; a torque beyond it activates its wheel's structure
  double torque_off = 2.0;  ///< N m; the active structure stays while |T| exceeds it
  /// The free-rolling (unmodelled) wheel's force spins it with the bike,
  /// F_xo = -(I_o/r_o^2) dv_x/dt; false: F_xo = 0 as in the paper (see models.hpp).
  bool free_wheel_inertia = true;
  /// s after a hand-over during which mu_max is held and a_x is not used: the wheel that was
  /// just released still carries its slip (neither driven nor free rolling), a force the new
  /// structure does not model.
  double switch_hold = 0.05;

  /// The defaults of each filter: the in-class values are the joint filter's ("ekf"); the
  /// switching filter ("ekf-paper") differs in the noise tuning (both tuned on paper_sawtooth,
  /// docs/ekf.md): q_omega 0.2, q_mu 0.01, sigma_ax 0.1.
  static EkfOptions defaults(bool paper);

  /// Throws InputError (key named) on violated cross-field rules.
  void validate(const std::string& file = "") const;
  /// Reads the options mapping; `paper` admits the switching keys. Unknown keys are left for
  /// the caller's finish() (the registry calls it), wrong types / ranges throw InputError.
  static EkfOptions fromConfig(const ConfigMap& map, bool paper);
};

}  // namespace motomu::ekf
