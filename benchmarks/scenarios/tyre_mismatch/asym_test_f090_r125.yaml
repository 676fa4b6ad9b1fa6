# Per-tyre asymmetric slip-stiffness mismatch: the plant's front and rear tyres are off the
# .tir files' stiffness by different amounts (front_tyre_scaling / rear_tyre_scaling, both
# per tyre; docs/plant.md). The estimators presume the files' stiffness.
# Held-out scenario of benchmarks/suites/recommended.yaml: another schedule (steps at
# 10, 22, ... s to 0.55, 0.35, 0.65).
name: asym_test_f090_r125
description: "sawtooth, plant LKX front 0.90 / rear 1.25, another friction schedule (held out)"
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
front_tyre_scaling: {LKX: 0.90}
rear_tyre_scaling: {LKX: 1.25}
initial_speed: 20.0
duration: 96.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.05, omega1: 0.05, omega2: 0.05}
  bias: {ax: 0.0, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
friction:
  - {t: 0.0, lambda_mux: 1.0}
  - {t: 10.0, lambda_mux: 0.55}
  - {t: 22.0, lambda_mux: 0.9}
  - {t: 34.0, lambda_mux: 0.35}
  - {t: 46.0, lambda_mux: 1.0}
  - {t: 58.0, lambda_mux: 0.65}
  - {t: 70.0, lambda_mux: 0.95}
seed: 34
