# Tuned by motomu tune (docs/tuning.md); a complete estimator config.
# command: motomu tune benchmarks/suites/tuning.yaml --estimator ekf-fitted --params q_mu,q_omega,sigma_ax,sigma_omega1,sigma_omega2 --evaluations 40 --algorithm sbplx --safety-weight 1 --seed 1 --out benchmarks/estimators/ekf-fitted-tuned.yaml
# search: 40 of 40 evaluations (sbplx), status maxeval_reached, 100 s
# parameters: q_mu 0.005 -> 0.02581; q_omega 2 -> 1.083; sigma_ax 0.3 -> 1.988; sigma_omega1 0.3 -> 0.3773; sigma_omega2 0.3 -> 0.3;
# objective (mean delay / window, not converged = 1): train 0.6556 -> 0.4936 (24 cases), held-out test 0.6263 -> 0.6275 (24 cases)
type: ekf
name: ekf-fitted-tuned
description: "ekf-fitted with noise settings tuned by motomu tune on the training part of the tuning suite"
model:
  simplified_mf_file: ../../data/tyres/simplified_sport_tourer.yaml
options:
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5
  omega_sigma0: 1.0
  q_vx: 0.0005
  q_omega: 1.0825013164117492
  q_mu: 0.025814316432050417
  mu_sigma_max: 0.8
  sigma_ax: 1.9879722472986958
  sigma_omega1: 0.37733807514458617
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
  loads: ground-force
  load_floor: 0.05
  ax_offset: {mode: estimate, sigma0: 0.3, q: 1.0e-4}
