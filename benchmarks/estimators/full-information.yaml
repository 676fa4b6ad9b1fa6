# The full-information reference `full-information` (docs/information.md): the MHE's window
# NLP (every option as in mhe.yaml) over all the data since the start, up to window_s, solved
# at every node; no wall-clock budget. Offline: not a real-time estimator (reports mark it).
type: full-information
name: full-information
description: "Offline reference: the MHE's NLP over all data since the start (not real-time)"
model:
  same_tyres: false        # as mhe.yaml
options:
  # The longest data span of one NLP. The paper suites' friction steps are 12 s apart: a 12 s
  # window holds all the data since the last step (the data before it only pull mu_max toward
  # the previous road). window_s x rate <= 500 nodes.
  window_s: 12
  rate: 25                 # Hz, nodes = solves, as mhe.yaml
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
  q_omega: 1.0
  q_mu: 0.01
  vx_min: 0.1
  mu_lower: 0.05
  mu_upper: 1.6
  arrival: ekf             # the data older than window_s (docs/information.md: its effect)
  arrival_mean: filtered
  hessian: gauss-newton
  warm_start: primal-dual
  stiffness_limit: 2.0
  max_substeps: 16
  load_floor: 0.05
  max_gap: 0.05
  v_hold: 2.0
  torque_limit: 5000
  ax_limit: 30
  omega_limit: 500
  ipopt:
    # Tighter than the MHE's 1e-1: a reference solves to convergence.
    tol: 1.0e-3
    acceptable_tol: 1.0e-2
    acceptable_iter: 2
    max_iter: 100
    mu_init: 1.0e-6
    mu_strategy: monotone
    bound_push: 1.0e-3
    bound_mult_init_method: mu-based
    warm_start_bound_push: 1.0e-6
    warm_start_mult_bound_push: 1.0e-6
    mumps_mem_percent: 5
    reoptimize: true
    print_level: 0
