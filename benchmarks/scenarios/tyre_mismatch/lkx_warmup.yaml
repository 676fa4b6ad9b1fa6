# paper_sawtooth with plant tyres warming up: LKX of both tyres rises linearly from 0.8 at
# t = 0 to 1.0 at t = 60 s and stays there (tyre_schedule, docs/plant.md). The estimators
# presume the files' stiffness. Suite benchmarks/suites/tyre_mismatch.yaml.
name: lkx_warmup
description: paper_sawtooth, plant LKX drifting 0.8 -> 1.0 over the first 60 s (tyre warm-up)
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
  - {t: 12.0, lambda_mux: 0.6}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.4}
  - {t: 48.0, lambda_mux: 1.0}
  - {t: 60.0, lambda_mux: 0.7}
  - {t: 72.0, lambda_mux: 1.0}
seed: 1
tyre_schedule:
  - {t: 0.0, tyre: both, LKX: 0.8}
  - {t: 60.0, tyre: both, LKX: 1.0}
