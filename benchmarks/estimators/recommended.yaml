# The recommended estimator: start here when nobody has measured your bike's tyres
# (docs/two_timescale.md; chosen on the training part of benchmarks/suites/recommended.yaml,
# scored on its held-out part). Used by `motomu estimate` without --estimator/--config and by
# Python `Estimator.shipped()`.
#
# Two time scales: the fast part, the MHE with each tyre's simplified MF fitted to its .tir
# file (mhe-fitted), estimates mu_max at every sample with the per-tyre slip-stiffness scales
# k_1, k_2 taken as known; the slow part fits k_1, k_2 over the last 20 s of riding every 5 s
# and hands each to the fast part once its std is at or below 0.02 (as 1 while it is within
# 3 std of 1). Where the tyre is the .tir file this is mhe-fitted; where it is softer or
# stiffer (wear, temperature, pressure, another tyre of the size) it learns the tyre within
# seconds of riding.
#
# Your bike: `motomu estimate --bike BIKE.yaml --front-tyre F.tir --rear-tyre R.tir` (Python
# `Estimator.shipped(bike=..., front_tyre=..., rear_tyre=...)`): the simplified MF is refitted
# to those files at construction. A production bike's CAN wheel speeds and drive-torque lag
# need `type: aligned` around it (docs/sensors.md; recommended_production.yaml shows how).
type: two-timescale
name: recommended
description: "The default: mhe-fitted with a downward jump test and the slip stiffness of each tyre learnt over 20 s windows (two-timescale)"
# The fast part is mhe-fitted with the downward jump test of mu_max (docs/mhe.md): every 5th
# solve (0.2 s) the window is solved again without its prior on mu_max, from a quarter of
# mu_hat, and the evidence for a lower road is accumulated; past 10 the belief is replaced.
# It ends the seconds of over-estimation after a large downward step, which the window alone
# cannot see while the rider's forces sit in the model tyre's linear range (training: max
# over-estimation on the robustness scenarios 3.56 -> 1.60 s, every other cell the same or
# better). mhe-fitted keeps its 20 ms wall-clock budget per solve (a hard real-time bound; a
# solve stopped by the clock depends on the machine's load, so the suites set budget_ms: 0
# in the fast part for results identical across runs).
fast:
  use: mhe-fitted
  options: {jump_threshold: 10, jump_period: 5, jump_accumulate: true}
slow:
  window_s: 20              # s, data span of one solve
  period_s: 5               # s, between two solves
  rate: 10                  # Hz, nodes in the window (random walk of mu_max)
  stride: 2                 # every 2nd 1 kHz sample enters the model
  min_window_s: 2           # s, shortest span solved (start, after a gap or a hold)
  mu_huber_delta: 1.0       # Huber threshold of the whitened mu_max increment
  # Random walk of k_i between windows (1/s): the chain of windows forgets a warming tyre's
  # old stiffness within about a window (training: 97 % converged at e = 0.8 on the
  # tyre-mismatch scenarios against 93 % with the default 1e-5).
  slip_stiffness: {q: 1.0e-4}
adopt:
  stiffness: 0.02           # largest std of k_i handed to the fast estimator
  # A learnt k_i within 3 std of the file's (1) is handed on as 1: where the data cannot tell
  # the tyre from the .tir file's, the fast part keeps the file's stiffness (training: the
  # steps converged at e = 0.5 rose from 8 to 12 of 12 matched, 14 to 20 of 24 low-grip; with
  # 2 std a 2 % transient of k around friction steps at low excitation passed the test).
  significance: 3
