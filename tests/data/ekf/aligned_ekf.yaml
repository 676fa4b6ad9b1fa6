# The joint EKF behind the measurement alignment (conformance fixture): wheel speeds aged 5 ms,
# a_x averaged over 10 ms, engine orders removed (ratio searched, a short search window so
# that the short fixture logs reach the search and its refinement).
type: aligned
name: aligned-ekf
inner:
  type: ekf
  model:
    same_tyres: true
    simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
  options: {}
alignment:
  wheel_speed_age: 0.005
  ax_window: 0.010
  vibration: {orders: [1, 2], engine_ratio: auto, search_window: 0.2}
