# The two-timescale estimator (docs/two_timescale.md) with the fitted joint EKF as the fast
# part: ekf-fitted runs at every sample with the slip stiffness scales k_1, k_2 taken as
# known; the slow estimator fits them over a long window of past samples at a low rate and
# hands each one over once its std is at or below adopt.stiffness. The slow options are
# recommended.yaml's (chosen with the MHE as the fast part on the training part of
# benchmarks/suites/recommended.yaml); the EKF's own measurements are in docs/two_timescale.md.
type: two-timescale
name: two-timescale-ekf
description: "ekf-fitted as the fast part with the slip stiffness of each tyre learnt over 20 s windows"
fast: ekf-fitted            # any shipped name, a .yaml file or {use: NAME, options: {...}}
slow:
  window_s: 20              # s, data span of one solve
  period_s: 5               # s, between two solves
  rate: 10                  # Hz, nodes in the window (random walk of mu_max)
  stride: 2                 # every stride-th 1 kHz sample enters the model
  min_window_s: 2           # s, shortest span solved (start, after a gap or a hold)
  mu_huber_delta: 1.0       # Huber threshold of the whitened mu_max increment (0: quadratic)
  slip_stiffness: {q: 1.0e-4}   # 1/s, random walk of k_i between windows
adopt:
  stiffness: 0.02           # largest std of k_i handed to the fast estimator
