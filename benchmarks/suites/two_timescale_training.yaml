# The options of the two-timescale estimator `recommended` were chosen here, on the training
# part only (docs/two_timescale.md, "Choosing the options"):
#   motomu run benchmarks/suites/two_timescale_training.yaml --part train
# The scenarios and seeds are recommended.yaml's (its held-out part scores the choice; do not
# choose on `--part test`). w20-q1e-4-z3-jump is recommended.yaml (w20-q1e-4-z3 without the
# fast part's jump test, w20-q1e-4 also without adopt's significance test); w40-ekf has the
# joint EKF as the fast part. About 40 min on the 2-core machine (10 estimators x 104 cases).
name: two_timescale_training
description: >-
  Slow-part variants of the two-timescale estimator on the training scenarios of the
  recommended suite (matched, tyre mismatch, robustness, low grip).
scenarios:
  # Matched tyres: the paper's sawtooth (training seeds and held-out seeds) and a held-out
  # schedule.
  - {file: ../scenarios/paper_sawtooth.yaml, name: matched.paper_sawtooth, role: both}
  - file: ../scenarios/paper_sawtooth.yaml
    name: matched.heldout_schedule
    role: test
    set:
      seed: 51
      friction:
        - {t: 0.0, lambda_mux: 1.0}
        - {t: 10.0, lambda_mux: 0.55}
        - {t: 22.0, lambda_mux: 0.9}
        - {t: 34.0, lambda_mux: 0.35}
        - {t: 46.0, lambda_mux: 1.0}
        - {t: 58.0, lambda_mux: 0.65}
        - {t: 70.0, lambda_mux: 0.95}
  # Slip stiffness off the files' (benchmarks/suites/tyre_mismatch.yaml's split: 0.85, 1.15,
  # the drift and a training warm-up are training data; 0.7, 1.3 and the warm-ups held out),
  # and per tyre.
  - {file: ../scenarios/tyre_mismatch/lkx_085.yaml, name: mismatch.lkx_085, role: train}
  - {file: ../scenarios/tyre_mismatch/lkx_115.yaml, name: mismatch.lkx_115, role: train}
  - {file: ../scenarios/tyre_mismatch/train_drift.yaml, name: mismatch.train_drift, role: train}
  - {file: ../scenarios/tyre_mismatch/train_warmup.yaml, name: mismatch.train_warmup, role: train}
  - {file: ../scenarios/tyre_mismatch/asym_train_f085_r105.yaml, name: mismatch.asym_train_f085_r105, role: train}
  - {file: ../scenarios/tyre_mismatch/asym_train_f110_r090.yaml, name: mismatch.asym_train_f110_r090, role: train}
  - {file: ../scenarios/tyre_mismatch/lkx_070.yaml, name: mismatch.lkx_070, role: test}
  - {file: ../scenarios/tyre_mismatch/lkx_130.yaml, name: mismatch.lkx_130, role: test}
  - {file: ../scenarios/tyre_mismatch/lkx_warmup.yaml, name: mismatch.lkx_warmup, role: test}
  - {file: ../scenarios/tyre_mismatch/asym_test_f120_r095.yaml, name: mismatch.asym_test_f120_r095, role: test}
  - {file: ../scenarios/tyre_mismatch/asym_test_f090_r125.yaml, name: mismatch.asym_test_f090_r125, role: test}
  - {file: ../scenarios/tyre_mismatch/asym_test_front_warmup.yaml, name: mismatch.asym_test_front_warmup, role: test}
  # Away from paper_sawtooth (benchmarks/suites/robustness.yaml's split).
  - {file: ../scenarios/robustness/train_touring.yaml, name: robustness.train_touring, role: train}
  - {file: ../scenarios/robustness/train_noise3.yaml, name: robustness.train_noise3, role: train}
  - {file: ../scenarios/robustness/train_ax_bias.yaml, name: robustness.train_ax_bias, role: train}
  - {file: ../scenarios/robustness/train_torque_noise.yaml, name: robustness.train_torque_noise, role: train}
  - {file: ../scenarios/robustness/test_touring_noisy.yaml, name: robustness.test_touring_noisy, role: test}
  - {file: ../scenarios/robustness/test_large_steps.yaml, name: robustness.test_large_steps, role: test}
  - {file: ../scenarios/robustness/test_small_steps.yaml, name: robustness.test_small_steps, role: test}
  - {file: ../scenarios/robustness/test_fast.yaml, name: robustness.test_fast, role: test}
  # Low grip only (0.2 ... 0.55).
  - {file: ../scenarios/low_grip/train_a.yaml, name: low_grip.train_a, role: train}
  - {file: ../scenarios/low_grip/train_b.yaml, name: low_grip.train_b, role: train}
  - {file: ../scenarios/low_grip/test_a.yaml, name: low_grip.test_a, role: test}
  - {file: ../scenarios/low_grip/test_b.yaml, name: low_grip.test_b, role: test}
estimators:
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
  - type: two-timescale
    name: w40
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 40, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w40-ekf
    fast: ekf-fitted
    slow: {window_s: 40, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w40-trend
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 40, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0, stiffness_trend: true, trend_bound: 0.01}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w20
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 20, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w20-trend
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 20, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0, stiffness_trend: true}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w20-p2
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 20, period_s: 2, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0}
    adopt: {stiffness: 0.02}
  - type: two-timescale
    name: w20-q1e-4
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 20, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0, slip_stiffness: {q: 1.0e-4}}
    adopt: {stiffness: 0.02}
  # recommended before the jump test (the significance test of adopt), and with it.
  - type: two-timescale
    name: w20-q1e-4-z3
    fast: {use: mhe-fitted, options: {budget_ms: 0}}
    slow: {window_s: 20, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0, slip_stiffness: {q: 1.0e-4}}
    adopt: {stiffness: 0.02, significance: 3}
  - type: two-timescale
    name: w20-q1e-4-z3-jump
    fast: {use: mhe-fitted, options: {budget_ms: 0, jump_threshold: 10, jump_period: 5, jump_accumulate: true}}
    slow: {window_s: 20, period_s: 5, rate: 10, stride: 2, min_window_s: 2, mu_huber_delta: 1.0, slip_stiffness: {q: 1.0e-4}}
    adopt: {stiffness: 0.02, significance: 3}
random_start_phase: true
reference_excitation: 0.8
sweep: [0.5, 0.6, 0.7, 0.8]
seeds: 2            # training seeds k = 0, 1
holdout_seeds: 2    # held-out seeds k = 2, 3 (the test part)
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
