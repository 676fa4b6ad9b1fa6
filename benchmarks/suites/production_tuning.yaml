# Tuning for a production motorcycle (docs/sensors.md, "Estimators that cope"): the estimators
# that model the production errors (ekf-production, mhe-production) get the same training data
# (two production bikes whose errors differ in size and sign from production_sawtooth.yaml,
# seeds k = 0, 1, grid {0.6, 0.8}) and the same budget; they are scored on the held-out
# production_sawtooth.yaml (sport tourer, typical errors) and test_touring.yaml (touring bike,
# 42-tooth rings, radius errors of the other sign), seeds k = 2, 3.
# Run: motomu tune benchmarks/suites/production_tuning.yaml --estimator NAME --out ...
name: production_tuning
description: >-
  Tuning of the production estimators on two production bikes, scored on held-out production
  scenarios and seeds.
scenarios:
  - {file: ../scenarios/production/train_touring.yaml, role: train}
  - {file: ../scenarios/production/train_sport.yaml, role: train}
  - {file: ../scenarios/production_sawtooth.yaml, role: test}
  - {file: ../scenarios/production/test_touring.yaml, role: test}
estimators:
  - ekf-production
  - {use: mhe-production, options: {budget_ms: 0}}
reference_excitation: 0.8
sweep: [0.6, 0.8]
seeds: 2            # training seeds k = 0, 1
holdout_seeds: 2    # held-out seeds k = 2, 3
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
tuning:
  evaluations: 40
  algorithm: sbplx
  safety_weight: 1.0
  params:
    ekf-production: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
    mhe-production: [q_mu, q_omega, sigma_ax, sigma_omega1, sigma_omega2]
