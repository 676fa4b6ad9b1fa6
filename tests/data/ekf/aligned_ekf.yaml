# The joint EKF behind the measurement alignment (conformance fixture): wheel speeds aged 5 ms,
# a_x averaged over 10 ms.
type: aligned
name: aligned-ekf
inner:
  type: ekf
  model:
    same_tyres: true
    simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
  options: {}
alignment: {wheel_speed_age: 0.005, ax_window: 0.010}
