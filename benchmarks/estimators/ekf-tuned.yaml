# Tuned by motomu tune (docs/tuning.md); a complete estimator config.
# command: motomu tune benchmarks/suites/tuning.yaml --estimator ekf --params q_mu,q_omega,sigma_ax,sigma_omega1,sigma_omega2 --evaluations 40 --algorithm sbplx --safety-weight 1 --seed 1 --out benchmarks/estimators/ekf-tuned.yaml
# search: 40 of 40 evaluations (sbplx), status maxeval_reached, 234 s
# parameters: q_mu 0.005 -> 0.007428; q_omega 2 -> 2.482; sigma_ax 0.05 -> 0.0394; sigma_omega1 0.3 -> 0.2175; sigma_omega2 0.3 -> 0.3;
# objective (mean delay / window, not converged = 1): train 1.1948 -> 1.1702 (24 cases), held-out test 0.9846 -> 0.9618 (24 cases)
type: ekf
name: ekf-tuned
description: "ekf with noise settings tuned by motomu tune on the training part of the tuning suite"
model:
  same_tyres: true
  simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
options:
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5
  omega_sigma0: 1.0
  q_vx: 0.0005
  q_omega: 2.481875521503439
  q_mu: 0.007427540085863879
  mu_sigma_max: 0.8
  sigma_ax: 0.03939620415468743
  sigma_omega1: 0.21750678908136664
  sigma_omega2: 0.3
  mu_lower: 0.05
  mu_upper: 1.6
  gate_chi2: 25.0
  gate_reset: 20
  ax_limit: 50.0
  omega_limit: 500.0
  torque_limit: 5000.0
  v_hold: 2.0
  lock_slip: 0.5
  hold_random_walk: true
  max_gap: 0.05
  stiffness_limit: 2.0
  max_substeps: 16
  loads: acceleration
  load_floor: 0.05
  ax_offset: {mode: fixed, sigma0: 0.3, q: 1.0e-4}
