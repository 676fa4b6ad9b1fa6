# Training scenario for the stiffness random walk (a drift unlike the held-out warm-up): LKX
# of both tyres falls linearly from 1.15 at t = 0 to 0.95 at t = 50 s (a tyre cooling down or
# losing pressure), friction steps of their own, seed 11. Used to choose slip_stiffness.q of
# the joint EKF (docs/ekf.md); not in any scoring suite.
name: train_drift
description: paper_sawtooth-like, plant LKX drifting 1.15 -> 0.95 over the first 50 s (a training drift for the stiffness random walk)
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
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
  - {t: 10.0, lambda_mux: 0.65}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.5}
  - {t: 48.0, lambda_mux: 1.0}
  - {t: 58.0, lambda_mux: 0.75}
  - {t: 72.0, lambda_mux: 1.0}
seed: 11
tyre_schedule:
  - {t: 0.0, tyre: both, LKX: 1.15}
  - {t: 50.0, tyre: both, LKX: 0.95}
