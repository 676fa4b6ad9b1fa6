# The joint EKF with everything a production motorcycle needs modelled (docs/sensors.md,
# "Estimators that cope"). Measured (e = 0.8): production_sawtooth 100 % of the steps over six
# seeds (median 9.7 s: slow), the held-out touring bike 100 % (7.7 s); hardly a bike whose
# drive-torque lag differs much from the one configured (50 ms logged, 30 ms inverted: 12 %).
# mhe-production is faster (1.2-1.3 s).
#  - alignment: every CAN wheel-speed value is put at the time it describes (its age: CAN
#    latency 10 ms + half the 10 ms frame + about 1 ms to the last tooth edge), the 30 ms
#    first-order lag of the engine map's drive torque is inverted, and the engine orders are
#    removed from a_x (without that the vibration breaks the filter: 0 %).
#  - the inner joint EKF estimates the accelerometer offset, the grade, the rear radius relative
#    to the front and both torque scales as states (the radius only in light riding,
#    utilisation <= 0.25: learn_below); its wheel-speed noise is that of a frame.
type: aligned
name: ekf-production
description: "ekf for a production bike: CAN wheel speeds and torque lag aligned, engine vibration cancelled, a_x offset, grade, radius and torque scale estimated"
alignment:
  wheel_speed_age: 0.016    # s
  torque_lag: {T1: 0.0, T2: 0.030}   # s
  # Engine orders removed from a_x (crank angle = engine ratio x rear wheel angle; the ratio of
  # the gear ridden is found from the data): the half orders up to the second cover four-stroke
  # engines of one to four cylinders.
  vibration: {orders: [0.5, 1, 1.5, 2], engine_ratio: auto}
inner:
  type: ekf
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
    q_omega: 2.0             # (rad/s)^2/s
    q_mu: 0.005               # 1/s, random walk of mu_max
    mu_sigma_max: 0.8
    # Measurement noise (standard deviations).
    sigma_ax: 0.05            # m/s^2
    sigma_omega1: 0.1         # rad/s (a CAN frame: the tone ring's error, docs/sensors.md)
    sigma_omega2: 0.1         # rad/s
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
    # Sensor and road errors as states (docs/ekf.md, "Sensor and road errors"): prior std
    # sigma0 around the nominal value, random walk q.
    ax_offset: {mode: estimate, sigma0: 0.3, q: 1.0e-4}     # m/s^2: zero-g offset + g sin(pitch)
    grade: {mode: estimate, sigma0: 0.5, q: 1.0e-2}         # m/s^2: g sin(road grade)
    radius_scale: {mode: estimate, sigma0: 0.02, q: 1.0e-8, learn_below: 0.25} # rear radius / presumed
    torque_scale: {mode: estimate, sigma0: 0.15, q: 1.0e-6} # wheel torque / logged torque
