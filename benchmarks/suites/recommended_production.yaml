# The production-bike condition of benchmarks/suites/recommended.yaml (same layout, same
# rules; docs/harness.md, "The recommended suite"): ABS tone rings on CAN, an accelerometer
# with offset, scale error and engine vibration, torques the bike believes, rolling radii off
# the bike file, a road grade (docs/sensors.md). Only estimators that align the CAN wheel
# speeds and invert the drive-torque lag can run here, and their alignment would misplace the
# clean 1 kHz samples of recommended.yaml: hence a suite of its own. The training and held-out
# split is benchmarks/suites/production_tuning.yaml's.
# The recommended estimator wrapped in the same alignment is one line more:
#   - {type: aligned, name: recommended-production, alignment: {wheel_speed_age: 0.016,
#      torque_lag: {T1: 0.0, T2: 0.030}}, inner: recommended}
name: recommended_production
description: >-
  Production bikes (tone rings, CAN, sensor and torque errors): training and held-out
  scenarios and seeds, random start phase per seed, the aligned estimators.
scenarios:
  - {file: ../scenarios/production/train_touring.yaml, name: production.train_touring, role: train}
  - {file: ../scenarios/production/train_sport.yaml, name: production.train_sport, role: train}
  - {file: ../scenarios/production_sawtooth.yaml, name: production.production_sawtooth, role: test}
  - {file: ../scenarios/production/test_touring.yaml, name: production.test_touring, role: test}
estimators:
  - {use: mhe-production, name: mhe-production, options: {budget_ms: 0}}
  - {use: mhe-production, name: mhe-production-k, options: {budget_ms: 0, slip_stiffness: {mode: estimate}}}
  - ekf-production
random_start_phase: true
reference_excitation: 0.8
sweep: [0.5, 0.6, 0.7, 0.8]
seeds: 2            # training seeds k = 0, 1
holdout_seeds: 2    # held-out seeds k = 2, 3 (the test part)
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
