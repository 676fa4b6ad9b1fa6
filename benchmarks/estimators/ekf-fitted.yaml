# The joint EKF (ekf.yaml) with the simplified MF of each tyre fitted to its full MF
# (data/tyres/simplified_sport_tourer.yaml, the file mhe-fitted uses; docs/identification.md)
# and the model choices that go with it: loads from the ground force (m a_x + drag, the loads
# the fitted file was fitted over, not the paper's a_x form), an a_x noise that covers the
# remaining model error as well as the sensor's (sigma_ax 0.3, as in mhe.yaml) and the
# accelerometer offset as a state. Chosen on the training scenarios of robustness.yaml
# (docs/tuning.md, "A model the robustness scenarios agree with"); for other tyres or a bike
# with other loads fit your own file the same way (motomu fit --simplified).
type: ekf
name: ekf-fitted
description: "ekf with each tyre's simplified MF fitted to its full MF and the ground-force loads"
model:
  simplified_mf_file: ../../data/tyres/simplified_sport_tourer.yaml   # same_tyres: false
options:
  # Initial state (v_x and omega_i start from the first wheel-speed samples).
  mu0: 1.0
  mu_sigma0: 0.4
  vx_sigma0: 0.5            # m/s
  omega_sigma0: 1.0         # rad/s
  # Process noise, continuous-time spectral densities (Q = diag(q) dt).
  q_vx: 0.0005              # (m/s)^2/s
  q_omega: 2.0             # (rad/s)^2/s
  q_mu: 0.005               # 1/s, random walk of mu_max
  mu_sigma_max: 0.8
  # Measurement noise (standard deviations).
  sigma_ax: 0.3             # m/s^2 (sensor noise + model error)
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
  loads: ground-force
  load_floor: 0.05          # each F_zi >= load_floor m g (lift-off is not modelled)
  # Accelerometer offset b (a_x = dv_x/dt + b: zero-g offset + g sin(mounting pitch)):
  # fixed (b = 0) | estimate (a state with prior std sigma0 [m/s^2] and random walk q
  # [(m/s^2)^2/s]; the loads then use a_x - b). Not the road grade (docs/ekf.md).
  ax_offset: {mode: estimate, sigma0: 0.3, q: 1.0e-4}
