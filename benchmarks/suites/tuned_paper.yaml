# The shipped configs against their tuned versions  on the paper study (docs/tuning.md):
# paper_sawtooth was not part of the tuning data, so this is held out too.
name: tuned_paper
description: >-
  ekf-paper, ekf, ekf-fitted and mhe, shipped vs tuned (tuning suite), on paper_sawtooth, e = 0.30 ... 0.95.
scenarios: ../scenarios/paper_sawtooth.yaml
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
sweep: {from: 0.30, to: 0.95, step: 0.05}
seeds: 20
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
