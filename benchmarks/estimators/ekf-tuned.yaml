# Tuned by motomu tune (docs/tuning.md); a complete estimator config.
# command: motomu tune benchmarks/suites/tuning.yaml --estimator ekf --params q_mu,q_omega,sigma_ax,sigma_omega1,sigma_omega2 --evaluations 40 --algorithm sbplx --safety-weight 0 --seed 1 --out benchmarks/estimators/ekf-tuned.yaml
# search: 40 of 40 evaluations (sbplx), status maxeval_reached, 256 s
# parameters: q_mu 0.005 -> 0.004291; q_omega 2 -> 2.944; sigma_ax 0.05 -> 0.1738; sigma_omega1 0.3 -> 0.3322; sigma_omega2 0.3 -> 0.8567;
# objective (mean delay / window, not converged = 1): train 0.9320 -> 0.6891 (24 cases), held-out test 0.9985 -> 0.8771 (24 cases)
type: ekf
name: ekf-tuned
model:
  same_tyres: true
  simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
options:
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5
  omega_sigma0: 1.0
  q_vx: 0.0005
  q_omega: 2.94441312968708
  q_mu: 0.004291051771626709
  mu_sigma_max: 0.8
  sigma_ax: 0.17382644073922815
  sigma_omega1: 0.3321942325148412
  sigma_omega2: 0.8567427172367872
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
