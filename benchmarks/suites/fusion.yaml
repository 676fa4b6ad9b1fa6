# Cause + effect (docs/fusion.md): the joint EKF and the MHE, each alone and fused with the
# fender wetness sensor, on wet patches the sensor sees and on patches it gets wrong (oil, sand,
# wet-but-grippy concrete), over the excitation sweep down to 0.2. The sensor's signal is
# simulated alongside every run (same speed trace and water heights) and classified at 40 Hz.
name: fusion
description: >-
  ekf, mhe, their fitted-model versions and the fused variants of all four on seen wet patches, sensor-blind patches and damp patches, e = 0.2 ... 0.8
scenarios:
  - ../scenarios/fusion_wet_patches.yaml
  - ../scenarios/fusion_blind_patches.yaml
  - ../scenarios/fusion_damp_patches.yaml
estimators:
  - ekf
  - ekf-fused
  - ekf-fitted
  - ekf-fitted-fused
  # Without the wall-clock budget (as in paper.yaml): results independent of the machine's load.
  - {use: mhe, name: mhe, options: {budget_ms: 0}}
  - {use: mhe-fused, name: mhe-fused, inner: {use: mhe, options: {budget_ms: 0}}}
  - {use: mhe-fitted, name: mhe-fitted, options: {budget_ms: 0}}
  - {use: mhe-fitted-fused, name: mhe-fitted-fused, inner: {use: mhe-fitted, options: {budget_ms: 0}}}
reference_excitation: 0.6
sweep: {from: 0.2, to: 0.8, step: 0.2}
seeds: 2
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 50
