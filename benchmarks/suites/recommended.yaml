# The conditions a recommended estimator must hold on (docs/harness.md, "The recommended
# suite"): the matched paper sawtooth, tyres whose slip stiffness is not the .tir files' (both
# tyres LKX 0.7 ... 1.3, a warm-up, front and rear off by different amounts), the robustness
# scenarios (other bike, noise, biases, schedules, speeds) and a low-grip schedule (levels
# 0.2 ... 0.55 only). The production bike (tone rings, CAN, torque errors) needs estimators with
# its alignment and is benchmarks/suites/recommended_production.yaml, same layout.
#
# Every condition has training scenarios (role: train, seeds k = 0, 1) and held-out ones
# (role: test) scored on the held-out seeds k = 2, 3 (holdout_seeds): choose settings with
# `--part train`, report `--part test`. paper_sawtooth is both (its held-out part: seeds 2, 3).
# Scenario names carry their condition before the dot (matched., mismatch., robustness.,
# low_grip.): scripts/recommended_table.py DIR prints one row per condition and estimator.
# random_start_phase: each seed starts the sawtooth at its own phase against the friction
# steps and the estimators' node grids (docs/harness.md).
#
# Estimators: the recommended one (benchmarks/estimators/recommended.yaml) against the best
# shipped configs.
name: recommended
description: >-
  Matched, tyre-mismatch (symmetric, warm-up, per-tyre asymmetric), robustness and low-grip
  conditions, training and held-out scenarios and seeds, random start phase per seed.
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
  # Fresh held-out tyres (docs/two_timescale.md, "How closely the fast part needs k"), written
  # before the short-window design was scored on them; scored once since.
  - {file: ../scenarios/tyre_mismatch/fresh_warmup_touring.yaml, name: fresh.warmup_touring, role: test}
  - {file: ../scenarios/tyre_mismatch/fresh_rear_warmup.yaml, name: fresh.rear_warmup, role: test}
  - {file: ../scenarios/tyre_mismatch/fresh_cooling.yaml, name: fresh.cooling, role: test}
  - {file: ../scenarios/tyre_mismatch/fresh_f095_r112.yaml, name: fresh.f095_r112, role: test}
  - {file: ../scenarios/tyre_mismatch/fresh_lkx_080.yaml, name: fresh.lkx_080, role: test}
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
  # The MHEs without the wall-clock budget (deterministic results, as in paper.yaml).
  - {use: recommended, name: recommended, fast: {use: mhe-fitted, options: {budget_ms: 0, jump_threshold: 10, jump_period: 5, jump_accumulate: true}}}
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
  - {use: mhe-fitted, name: mhe-fitted-k, options: {budget_ms: 0, slip_stiffness: {mode: estimate}}}
  - ekf-fitted
  - {use: ekf-fitted, name: ekf-fitted-k, options: {slip_stiffness: {mode: estimate}}}
random_start_phase: true
reference_excitation: 0.8
sweep: [0.5, 0.6, 0.7, 0.8]
seeds: 2            # training seeds k = 0, 1
holdout_seeds: 2    # held-out seeds k = 2, 3 (the test part)
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
