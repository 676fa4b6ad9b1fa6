# Per-tyre asymmetric slip-stiffness mismatch: the plant's front and rear tyres are off the
# .tir files' stiffness by different amounts (front_tyre_scaling / rear_tyre_scaling, both
# per tyre; docs/plant.md). The estimators presume the files' stiffness.
# Held-out scenario of benchmarks/suites/recommended.yaml: the front tyre warms up
# (tyre_schedule on the front only) while the rear is 10 % stiffer than its file.
name: asym_test_front_warmup
description: "sawtooth, front tyre warming up (LKX 0.75 -> 0.95 over 50 s), rear LKX 1.10 (held out)"
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
rear_tyre_scaling: {LKX: 1.10}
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
seed: 35
tyre_schedule:
  - {t: 0.0, tyre: front, LKX: 0.75}
  - {t: 50.0, tyre: front, LKX: 0.95}
