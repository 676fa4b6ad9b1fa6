# The information limit (docs/information.md): the paper study with the offline
# full-information reference beside the three estimators. Every report of every suite carries
# the Cramer-Rao information delay and threshold; this suite adds the best an estimator of the
# same model could do with all the data (the MHE's NLP over up to 12 s, solved at every node).
# Offline and slow (~1 min CPU per 96 s case for the reference): its own suite, not the main job.
# `--quick` (2 seeds, e in {0.4, 0.6, 0.8}) stays under 5 minutes with --jobs 2.
name: information
description: >-
  ekf-paper, ekf and mhe beside the full-information reference and the information bound on
  paper_sawtooth, e = 0.3 ... 0.9
scenarios: ../scenarios/paper_sawtooth.yaml
estimators:
  - ekf-paper
  - ekf
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - full-information   # benchmarks/estimators/full-information.yaml (offline)
reference_excitation: 0.8
sweep: {from: 0.30, to: 0.90, step: 0.10}
seeds: 3
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
