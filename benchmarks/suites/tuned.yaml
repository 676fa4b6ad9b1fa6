# The shipped configs against their tuned versions  (docs/tuning.md): tuned by
# `motomu tune benchmarks/suites/tuning.yaml` on the training scenarios and seeds only; this
# suite scores them with `--part test` on the held-out scenarios and seeds (4 of each, more
# than the tuning suite's 2), and with `--part all` on everything.
name: tuned
description: >-
  ekf-paper, ekf, ekf-fitted and mhe, shipped vs tuned on the training scenarios, scored on held-out robustness
  scenarios and seeds.
scenarios:
  - {file: ../scenarios/robustness/train_touring.yaml, role: train}
  - {file: ../scenarios/robustness/train_noise3.yaml, role: train}
  - {file: ../scenarios/robustness/train_ax_bias.yaml, role: train}
  - {file: ../scenarios/robustness/train_torque_noise.yaml, role: train}
  - {file: ../scenarios/robustness/test_touring_noisy.yaml, role: test}
  - {file: ../scenarios/robustness/test_large_steps.yaml, role: test}
  - {file: ../scenarios/robustness/test_small_steps.yaml, role: test}
  - {file: ../scenarios/robustness/test_fast.yaml, role: test}
estimators:
  - ekf-paper
  - ekf-paper-tuned
  - ekf
  - ekf-tuned
  - ekf-fitted
  - ekf-fitted-tuned
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe-tuned, name: mhe-tuned, options: {budget_ms: 0}}
reference_excitation: 0.8
sweep: [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
seeds: 4            # training seeds k = 0..3
holdout_seeds: 4    # held-out seeds k = 4..7 (the test part)
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
