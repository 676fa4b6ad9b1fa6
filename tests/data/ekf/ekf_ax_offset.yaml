# The joint EKF with the accelerometer offset estimated (conformance fixture of tests/ekf).
type: ekf
name: ekf-ax-offset
options:
  ax_offset: {mode: estimate, sigma0: 0.3, q: 1.0e-4}
