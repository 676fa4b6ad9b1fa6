# Plant tyres whose slip stiffness differs from the .tir files the estimators presume (LKX on
# both tyres 0.7 ... 1.3, and a warm-up drift 0.8 -> 1.0 over the first 60 s), with the
# presumed stiffness (`fixed`) and with the stiffness scale estimated (`slip_stiffness: {mode:
# estimate}`), for the joint EKF and the MHE; the paper's EKF (fixed by definition) as the
# reference. The matched tyres (paper_sawtooth) are the baseline of the delay goal.
# The estimate options are the defaults (sigma0 0.15, q 1e-5 /s, bounds [0.5, 1.6], EKF
# linear_utilisation 0.5); q was chosen on seed 1 of matched, lkx_085 and lkx_115 (train);
# lkx_070, lkx_130, lkx_warmup and seeds 2-3 are held out. mhe-k runs q 1e-4 (as measured).
# mhe-fitted / mhe-k-fitted: the MHE with the simplified MF fitted to the full MF (fitted on
# paper_sawtooth, i.e. on the matched scenario only; docs/mhe.md "Fitted simplified MF").
# docs/ekf.md, "Slip stiffness".
name: tyre_mismatch
description: >-
  Slip stiffness mismatch: plant LKX 0.7, 0.85, 1.15, 1.3 and a 0.8 -> 1.0 warm-up, fixed vs
  estimated stiffness for ekf and mhe, ekf-paper as the reference.
scenarios:
  - {file: ../scenarios/paper_sawtooth.yaml, name: matched}
  - {file: ../scenarios/tyre_mismatch/lkx_070.yaml}
  - {file: ../scenarios/tyre_mismatch/lkx_085.yaml}
  - {file: ../scenarios/tyre_mismatch/lkx_115.yaml}
  - {file: ../scenarios/tyre_mismatch/lkx_130.yaml}
  - {file: ../scenarios/tyre_mismatch/lkx_warmup.yaml}
estimators:
  - ekf-paper
  - {use: ekf, name: ekf}
  - {use: ekf, name: ekf-k, options: {slip_stiffness: {mode: estimate}}}
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe, name: mhe-k, options: {budget_ms: 0, slip_stiffness: {mode: estimate, q: 1.0e-4}}}
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
  - {use: mhe-fitted, name: mhe-k-fitted, options: {budget_ms: 0, slip_stiffness: {mode: estimate}}}
reference_excitation: 0.8
sweep: [0.4, 0.5, 0.6, 0.8]
seeds: 3
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
