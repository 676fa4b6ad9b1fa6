# Held-out scoring of the fusion (docs/fusion.md): the fusion options (priors, confidence, hold)
# were set on the scenarios of fusion.yaml (role train here); `motomu run ... --part test` scores
# them on other bikes, speeds, noise, biases, torque noise, sawtooth segments, water heights,
# surfaces and patch lengths (role test) with held-out seeds.
name: fusion_heldout
description: >-
  ekf, mhe and their fused variants; trained on fusion.yaml's scenarios, scored on held-out
  roads, bikes and sensor errors, e = 0.2 ... 0.8
scenarios:
  - {file: ../scenarios/fusion_wet_patches.yaml, role: train}
  - {file: ../scenarios/fusion_blind_patches.yaml, role: train}
  - {file: ../scenarios/fusion_damp_patches.yaml, role: train}
  - {file: ../scenarios/fusion_heldout/test_touring_asphalt.yaml, role: test}
  - {file: ../scenarios/fusion_heldout/test_concrete_mixed.yaml, role: test}
estimators:
  - ekf
  - ekf-fused
  - ekf-fitted
  - ekf-fitted-fused
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe-fused, name: mhe-fused, inner: {use: mhe, options: {budget_ms: 0}}}
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
  - {use: mhe-fitted-fused, name: mhe-fitted-fused, inner: {use: mhe-fitted, options: {budget_ms: 0}}}
reference_excitation: 0.6
sweep: {from: 0.2, to: 0.8, step: 0.2}
seeds: 2            # training seeds k = 0, 1 (as fusion.yaml)
holdout_seeds: 2    # held-out seeds k = 2, 3
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 50
# Each scenario's bike is the estimators' model bike (the default, stated for clarity).
estimator_bike: scenario
