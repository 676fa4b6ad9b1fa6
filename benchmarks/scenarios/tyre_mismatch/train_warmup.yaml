# Training scenario for a stiffening tyre (a warm-up unlike the held-out ones): the front
# tyre's LKX rises linearly from 0.85 to 1.05 and the rear's from 0.90 to 1.10 between
# t = 8 s and t = 48 s (0.005 /s, held outside), at 22 m/s, friction steps of their own, seed
# 17. Used to choose the two-timescale estimator's adopt.drift_* (docs/two_timescale.md); in
# the training part of benchmarks/suites/recommended.yaml only.
name: train_warmup
description: paper_sawtooth-like at 22 m/s, plant LKX rising 0.85 -> 1.05 (front) and 0.90 -> 1.10 (rear) from 8 to 48 s (a training warm-up)
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 22.0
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
  - {t: 11.0, lambda_mux: 0.7}
  - {t: 23.0, lambda_mux: 1.0}
  - {t: 35.0, lambda_mux: 0.45}
  - {t: 47.0, lambda_mux: 1.0}
  - {t: 59.0, lambda_mux: 0.6}
  - {t: 71.0, lambda_mux: 1.0}
seed: 17
tyre_schedule:
  - {t: 8.0, tyre: front, LKX: 0.85}
  - {t: 48.0, tyre: front, LKX: 1.05}
  - {t: 8.0, tyre: rear, LKX: 0.90}
  - {t: 48.0, tyre: rear, LKX: 1.10}
