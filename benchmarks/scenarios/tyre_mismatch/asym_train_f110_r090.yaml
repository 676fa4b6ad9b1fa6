# Per-tyre asymmetric slip-stiffness mismatch: the plant's front and rear tyres are off the
# .tir files' stiffness by different amounts (front_tyre_scaling / rear_tyre_scaling, both
# per tyre; docs/plant.md). The estimators presume the files' stiffness.
# Training scenario of benchmarks/suites/recommended.yaml (paper schedule).
name: asym_train_f110_r090
description: "paper_sawtooth, plant LKX front 1.10 / rear 0.90 (training)"
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
front_tyre_scaling: {LKX: 1.10}
rear_tyre_scaling: {LKX: 0.90}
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
  - {t: 12.0, lambda_mux: 0.6}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.4}
  - {t: 48.0, lambda_mux: 1.0}
  - {t: 60.0, lambda_mux: 0.7}
  - {t: 72.0, lambda_mux: 1.0}
seed: 32
