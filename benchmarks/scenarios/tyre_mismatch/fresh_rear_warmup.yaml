# Held out for the slow part's drift designs (written before any of them was scored on it):
# rear tyre warming LKX 0.9 -> 1.12 over 5-55 s, front constant 0.95. Suite benchmarks/suites/recommended.yaml (role: test).
name: fresh_rear_warmup
description: rear tyre warming LKX 0.9 -> 1.12 over 5-55 s, front constant 0.95
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0
duration: 84.0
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
  - {t: 13.0, lambda_mux: 0.65}
  - {t: 25.0, lambda_mux: 0.95}
  - {t: 37.0, lambda_mux: 0.45}
  - {t: 49.0, lambda_mux: 0.8}
  - {t: 61.0, lambda_mux: 0.5}
  - {t: 73.0, lambda_mux: 0.9}
seed: 67
tyre_schedule:
  - {t: 0.0, tyre: front, LKX: 0.95}
  - {t: 5.0, tyre: rear, LKX: 0.9}
  - {t: 55.0, tyre: rear, LKX: 1.12}
