# Held out for the slow part's drift designs (written before any of them was scored on it):
# touring bike, both tyres warming LKX 0.85 -> 1.0 over 0-45 s, 22 m/s. Suite benchmarks/suites/recommended.yaml (role: test).
name: fresh_warmup_touring
description: touring bike, both tyres warming LKX 0.85 -> 1.0 over 0-45 s, 22 m/s
bike: ../../../data/bikes/touring.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 22.0
duration: 84.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.06, omega1: 0.06, omega2: 0.06}
  bias: {ax: 0.0, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
friction:
  - {t: 0.0, lambda_mux: 0.95}
  - {t: 9.0, lambda_mux: 0.5}
  - {t: 21.0, lambda_mux: 0.85}
  - {t: 33.0, lambda_mux: 0.4}
  - {t: 45.0, lambda_mux: 0.9}
  - {t: 57.0, lambda_mux: 0.6}
  - {t: 69.0, lambda_mux: 1.0}
seed: 61
tyre_schedule:
  - {t: 0.0, tyre: both, LKX: 0.85}
  - {t: 45.0, tyre: both, LKX: 1.0}
