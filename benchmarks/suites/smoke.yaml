# A tiny suite for tests and CI: the paper sawtooth cut to 26 s (steps 1.0 -> 0.6 -> 1.0),
# the two EKFs, 2 seeds, two grid points. Runs in a few seconds.
name: smoke
description: paper_sawtooth cut to 26 s, EKFs only, 2 seeds, sweep {0.6, 0.8}
scenarios: ../scenarios/paper_sawtooth.yaml
duration_s: 26.0
estimators:
  - ekf-paper
  - ekf
reference_excitation: 0.8
sweep: [0.6, 0.8]
seeds: 2
