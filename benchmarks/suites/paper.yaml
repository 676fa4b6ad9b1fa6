# The default suite (the README's main command): the paper's Fig. 2 sawtooth with its friction
# steps, the paper's switching EKF, the joint EKF and the MHE, compared at the reference
# excitation over 20 Monte-Carlo seeds, and over the full excitation sweep.
# Format and metric rules: docs/harness.md.
name: paper
description: >-
  Klinger et al. Fig. 2 study: adaption delays at e = 0.8 and the excitation threshold over
  e = 0.30 ... 0.95, for ekf-paper, ekf and mhe.
scenarios: ../scenarios/paper_sawtooth.yaml
estimators:
  - ekf-paper   # benchmarks/estimators/ekf-paper.yaml
  - ekf
  # The shipped MHE without its wall-clock budget (budget_ms: 20 in mhe.yaml): a solve stopped
  # by the clock depends on the machine's load, which would make the study differ between
  # runs and job counts. Ipopt's max_iter still bounds every solve; the update-time columns
  # show whether the MHE would meet a real-time budget.
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
reference_excitation: 0.8
sweep: {from: 0.30, to: 0.95, step: 0.05}
seeds: 20            # seed_k = base_seed + k, base_seed = the scenario's seed
band: 0.10           # convergence band: |mu_hat - mu_max| <= 0.10 mu_max
required_fraction: 0.95
rmse_skip_s: 1.0     # RMSE and max |error| ignore the first second
trace_rate_hz: 100
