# The joint EKF with the rear radius scale and the torque scales estimated (conformance
# fixture; the full layout of the sensor and road error states, grade and offset fixed).
type: ekf
name: ekf-error-states
model:
  same_tyres: true
  simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
options:
  radius_scale: {mode: estimate}
  torque_scale: {mode: estimate}
