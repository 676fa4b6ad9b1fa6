# Scenarios unlike paper_sawtooth (docs/tuning.md): the touring bike, 2-3x sensor noise, a_x
# biases, torque noise, small steps (1.0 -> 0.85) and large ones (to 0.25), speeds 15-33 m/s.
# The train_* scenarios are the training data of `motomu tune` (benchmarks/suites/tuning.yaml);
# the test_* scenarios, with other combinations, magnitudes, schedules and speeds, are held out:
# `motomu run benchmarks/suites/robustness.yaml --part test` scores them on held-out seeds.
name: robustness
description: >-
  Robustness of ekf-paper, ekf and mhe away from paper_sawtooth: 4 training and 4 held-out
  scenarios (other bikes, noise, biases, torque noise, schedules and speeds).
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
  - ekf
  - ekf-fitted
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
reference_excitation: 0.8
sweep: [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
seeds: 4            # training seeds k = 0..3
holdout_seeds: 4    # held-out seeds k = 4..7 (the test part)
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
