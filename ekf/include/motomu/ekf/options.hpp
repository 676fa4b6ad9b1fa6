#pragma once
/// @file options.hpp
/// Tuning options of the friction EKFs (`ekf-paper`, `ekf`): the options every estimator
/// shares (EstimatorOptions, estimation/estimator_options.hpp) and the filters' own. Every value
/// has a default (the shipped benchmarks/estimators/*.yaml repeat them) and a range in the
/// option tables; `validate()` checks ranges and cross-field rules. docs/ekf.md explains each
/// option. No YAML here: the reader is ekf/src/options.cpp.

#include <optional>
#include <string>
#include <vector>

#include "motomu/estimation/estimator_options.hpp"

namespace motomu {
class ConfigMap;
}

namespace motomu::ekf {

/// Which of the two filters an options set is for.
enum class EkfVariant {
  kJoint,     ///< "ekf": one four-state filter
  kSwitching  ///< "ekf-paper": the paper's switching single-wheel structures
};

struct EkfOptions : EstimatorOptions {
  double mu_sigma_max = 0.8;  ///< cap of the std of mu_max (row/column scaled, stays PD)
  double gate_chi2 = 25.0;    ///< per-channel chi-square (1 dof) innovation gate; 0 = off
  /// After this many consecutive gate rejections a channel's next value bypasses the gate
  /// (a lost track, not an outlier); 0 = never.
  int gate_reset = 20;
  double lock_slip = 0.5;        ///< measured |kappa_i| above it = locked/spinning wheel: hold
  bool hold_random_walk = true;  ///< keep the mu_max random walk running while held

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

  /// The defaults of each filter: the shared block's values are the joint filter's ("ekf");
  /// the switching filter ("ekf-paper") differs in the noise tuning (both tuned on
  /// paper_sawtooth, docs/ekf.md): q_omega 0.2, q_mu 0.01, sigma_ax 0.1.
  static EkfOptions defaults(EkfVariant variant);

  /// The numeric keys of the filters' own options with their ranges (the switching keys only
  /// for kSwitching).
  static const OptionTable<EkfOptions>& table(EkfVariant variant);
  /// Every numeric key of a variant (shared and own) with its range, for tools.
  static std::vector<NumericOption> numericOptions(EkfVariant variant);

  /// The first violated range or cross-field rule, if any.
  std::optional<OptionViolation> firstViolation(EkfVariant variant) const;
  /// @throws InputError (key "options.KEY") on a violated range or cross-field rule.
  void validate(EkfVariant variant) const;
  /// Reads the options mapping. Unknown keys are left for the caller's finish() (the registry
  /// calls it); wrong types, ranges and rules throw InputError naming file, line and key.
  static EkfOptions fromConfig(const ConfigMap& map, EkfVariant variant);
};

}  // namespace motomu::ekf
