# Tuned by motomu tune (docs/tuning.md); a complete estimator config.
# command: motomu tune benchmarks/suites/tuning.yaml --estimator mhe --params q_mu,q_omega,sigma_ax,sigma_omega1,sigma_omega2 --evaluations 40 --algorithm sbplx --safety-weight 1 --seed 1 --out benchmarks/estimators/mhe-tuned.yaml
# search: 40 of 40 evaluations (sbplx), status maxeval_reached, 911 s
# parameters: q_mu 0.01 -> 0.009744; q_omega 1 -> 0.1; sigma_ax 0.3 -> 0.3; sigma_omega1 0.3 -> 0.3; sigma_omega2 0.3 -> 0.3;
# objective (mean delay / window, not converged = 1): train 0.5809 -> 0.5472 (24 cases), held-out test 0.7765 -> 0.7780 (24 cases)
type: mhe
name: mhe-tuned
description: "mhe with noise settings tuned by motomu tune on the training part of the tuning suite"
model:
  same_tyres: false
options:
  horizon: 5
  rate: 25
  mu_model: random-walk
  loads: ground-force
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5
  omega_sigma0: 1.0
  sigma_ax: 0.3
  sigma_omega1: 0.3
  sigma_omega2: 0.3
  q_vx: 0.05
  q_omega: 0.10000000000000002
  q_mu: 0.009744381362631208
  vx_min: 0.1
  mu_lower: 0.05
  mu_upper: 1.6
  arrival: ekf
  arrival_mean: filtered
  fixed_vx_sigma: 0.5
  fixed_omega_sigma: 1.0
  fixed_mu_sigma: 0.3
  huber_delta: 0
  hessian: gauss-newton
  warm_start: primal-dual
  budget_ms: 0
  stiffness_limit: 2.0
  max_substeps: 16
  load_floor: 0.05
  max_gap: 0.05
  v_hold: 2.0
  torque_limit: 5000
  ax_limit: 30
  omega_limit: 500
  ipopt:
    tol: 1.0e-1
    acceptable_tol: 1.0e-1
    acceptable_iter: 2
    max_iter: 50
    mu_init: 1.0e-6
    mu_strategy: monotone
    bound_push: 1.0e-3
    bound_mult_init_method: mu-based
    warm_start_bound_push: 1.0e-6
    warm_start_mult_bound_push: 1.0e-6
    mumps_mem_percent: 5
    reoptimize: true
    print_level: 0
