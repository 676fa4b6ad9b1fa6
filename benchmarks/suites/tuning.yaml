# The shared tuning study (docs/tuning.md): every estimator gets the same training data (the
# train_* scenarios of robustness.yaml, seeds k = 0, 1, grid {0.5, 0.7, 0.9}) and the same
# budget of objective evaluations; default and tuned options are scored on the held-out test_*
# scenarios with held-out seeds (k = 2, 3). Run: motomu tune benchmarks/suites/tuning.yaml
# --estimator NAME --out benchmarks/estimators/NAME-tuned.yaml (scripts/tune_all.sh: all four).
name: tuning
description: >-
  Fair automatic tuning of ekf-paper, ekf and mhe: same training data, same evaluation budget,
  scored on held-out scenarios and seeds.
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
reference_excitation: 0.7
sweep: [0.5, 0.7, 0.9]
seeds: 2            # training seeds k = 0, 1
holdout_seeds: 2    # held-out seeds k = 2, 3
tuning:
  evaluations: 40
  algorithm: sbplx
  safety_weight: 1.0   # over-estimation weighs as much as delay (docs/tuning.md)
  params:
    ekf-paper: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
    ekf: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
    ekf-fitted: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
    mhe: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
