# The moving-horizon estimator `mhe` (docs/mhe.md): Ipopt 3.11 with MUMPS on a window of the
# last N MHE intervals (40 ms at 25 Hz, each holding its forty 1 kHz samples). Every value
# below was chosen by measurement on benchmarks/scenarios/paper_sawtooth.yaml; docs/mhe.md
# ("Tuning", "Node rate") has the numbers.
type: mhe
name: mhe
description: "Moving-horizon estimator (Ipopt, 25 Hz nodes) with each tyre's own simplified MF by the .tir rule"
model:
  # The front wheel uses the front tyre's own simplified MF. With the paper's presumption of
  # equal tyres (same_tyres: true) the ~6 % stiffer front tyre pulls mu_max up to the bound.
  same_tyres: false
options:
  horizon: 5               # N intervals (0.2 s)
  # Hz, MHE nodes = solves; every 1 kHz sample in between is used. 25 Hz gives the delays and
  # thresholds of 100 Hz (docs/mhe.md, "Node rate") at a quarter of the Ipopt calls.
  rate: 25
  mu_model: random-walk    # random-walk (node state) | constant (over the window)
  loads: ground-force      # F_z from m a_x + aerodynamic drag | acceleration (paper form)
  # Prior of the first node.
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5           # m/s
  omega_sigma0: 1.0        # rad/s
  # Measurement noise (std, sensor noise plus model mismatch).
  sigma_ax: 0.3            # m/s^2
  sigma_omega1: 0.3        # rad/s
  sigma_omega2: 0.3        # rad/s
  # Process noise densities.
  q_vx: 0.05               # (m/s)^2/s
  q_omega: 1.0             # (rad/s)^2/s
  q_mu: 0.01               # 1/s
  # Bounds (true NLP bounds).
  vx_min: 0.1              # m/s
  mu_lower: 0.05
  mu_upper: 1.6
  # Arrival cost.
  arrival: ekf             # ekf (covariance update) | fixed
  arrival_mean: filtered   # filtered | smoothed
  fixed_vx_sigma: 0.5      # fixed weight (mode fixed, and fall-back of a failed update)
  fixed_omega_sigma: 1.0
  fixed_mu_sigma: 0.3
  huber_delta: 0           # 0: least squares; > 0: Huber threshold (whitened residual)
  jump_threshold: 0        # > 0: downward jump test of mu_max with this likelihood-ratio threshold
  jump_period: 1           # solves between two jump tests
  jump_accumulate: false   # accumulate the evidence over windows (a CUSUM) or test each alone
  jump_solver: ceres       # ceres | ipopt: the jump test's second solve
  hessian: gauss-newton    # gauss-newton | exact
  warm_start: primal-dual  # primal | primal-dual (shifted bound multipliers)
  budget_ms: 20            # wall-clock budget per solve (checked every Ipopt iteration)
  # Discretisation and plausibility.
  stiffness_limit: 2.0     # max h*lambda of an RK4 sub-step (slip mode)
  max_substeps: 16
  load_floor: 0.05
  max_gap: 0.05            # s; a longer sample gap restarts the window
  v_hold: 2.0              # m/s; slower: window stopped, mu_max held
  torque_limit: 5000       # N m
  ax_limit: 30             # m/s^2
  omega_limit: 500         # rad/s
  ipopt:
    tol: 1.0e-1            # dual infeasibility; ~1e-3 in mu_max, 1.08 iterations per solve
    acceptable_tol: 1.0e-1
    acceptable_iter: 2
    max_iter: 50           # up to 33 needed right after the 0.547 -> 1.369 step at 25 Hz
    mu_init: 1.0e-6
    mu_strategy: monotone
    bound_push: 1.0e-3
    bound_mult_init_method: mu-based
    warm_start_bound_push: 1.0e-6
    warm_start_mult_bound_push: 1.0e-6
    mumps_mem_percent: 5
    reoptimize: true       # ReOptimizeTNLP for same-size windows (7 % less CPU)
    print_level: 0
