# Tuned by motomu tune (docs/tuning.md); a complete estimator config.
# command: motomu tune benchmarks/suites/tuning.yaml --estimator ekf-paper --params q_mu,q_omega,sigma_ax,sigma_omega1,sigma_omega2 --evaluations 40 --algorithm sbplx --safety-weight 1 --seed 1 --out benchmarks/estimators/ekf-paper-tuned.yaml
# search: 40 of 40 evaluations (sbplx), status maxeval_reached, 149 s
# parameters: q_mu 0.01 -> 0.01433; q_omega 0.2 -> 0.1795; sigma_ax 0.1 -> 0.09883; sigma_omega1 0.3 -> 0.3423; sigma_omega2 0.3 -> 0.3;
# objective (mean delay / window, not converged = 1): train 1.0461 -> 1.0310 (24 cases), held-out test 1.1199 -> 1.1107 (24 cases)
type: ekf-paper
name: ekf-paper-tuned
description: "ekf-paper with noise settings tuned by motomu tune on the training part of the tuning suite"
model:
  same_tyres: true
  simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
options:
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5
  omega_sigma0: 1.0
  q_vx: 0.0005
  q_omega: 0.1795374264894629
  q_mu: 0.014330125702369625
  mu_sigma_max: 0.8
  sigma_ax: 0.09882641626798556
  sigma_omega1: 0.3422726767576376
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
  torque_on: 5.0
  torque_off: 2.0
  free_wheel_inertia: true
  switch_hold: 0.05
