# The switching friction EKF of Klinger et al. (docs/ekf.md): drive structure (input T_2,
# states v_x, omega_2, mu_max; measurements a_x, omega_2) and front-brake structure (T_1;
# v_x, omega_1, mu_max; a_x, omega_1), switched by the torques; one mu_max for both tyres.
# Every option below is the built-in default (tuned on benchmarks/scenarios/paper_sawtooth.yaml
# at e = 0.8, see docs/ekf.md); delete a line to fall back to the same default.
type: ekf-paper
name: ekf-paper
description: "The paper's switching EKF (Klinger et al.): drive or front-brake structure by the torques, one mu_max"
model:
  same_tyres: true          # the rear tyre's simplified MF on both wheels (paper)
  simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
options:
  # Initial state (v_x and omega_i start from the first wheel-speed samples).
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5            # m/s
  omega_sigma0: 1.0         # rad/s
  # Process noise, continuous-time spectral densities (Q = diag(q) dt).
  q_vx: 0.0005              # (m/s)^2/s
  q_omega: 0.2              # (rad/s)^2/s
  q_mu: 0.01                # 1/s, random walk of mu_max
  mu_sigma_max: 0.8
  # Measurement noise (standard deviations).
  sigma_ax: 0.1             # m/s^2
  sigma_omega1: 0.3         # rad/s
  sigma_omega2: 0.3         # rad/s
  # Bounds, gate, plausibility.
  mu_lower: 0.05
  mu_upper: 1.6
  gate_chi2: 25.0           # per channel, 1 dof; 0 = off
  gate_reset: 20            # consecutive rejections after which a channel is re-admitted
  ax_limit: 50.0            # m/s^2
  omega_limit: 500.0        # rad/s
  torque_limit: 5000.0      # N m
  # Degraded operation.
  v_hold: 2.0               # m/s
  lock_slip: 0.5
  hold_random_walk: true
  max_gap: 0.05             # s
  # Discretisation: RK4 sub-steps so that h lambda_slip <= stiffness_limit.
  stiffness_limit: 2.0
  max_substeps: 16
  # Loads F_zi from the previous step's measured a_x (paper form) | ground-force (m a_x + drag).
  loads: acceleration
  load_floor: 0.05          # each F_zi >= load_floor m g (lift-off is not modelled)
  # Structure switching (hysteresis on |T_i|) and the free-rolling wheel's inertia.
  torque_on: 5.0            # N m
  torque_off: 2.0           # N m
  free_wheel_inertia: true
  switch_hold: 0.05         # s: mu_max held, a_x unused after a hand-over
