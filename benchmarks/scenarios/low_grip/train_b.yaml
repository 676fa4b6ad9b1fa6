# Low-grip schedule: every friction level between 0.2 and 0.55 (wet to icy roads; the
# scenarios with dry steps to 1.0 never ask the estimators for this). Tyres as the files.
# Training scenario of benchmarks/suites/recommended.yaml.
name: low_grip_train_b
description: "sawtooth, low grip only, another order and step times (training)"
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
  - {t: 0.0, lambda_mux: 0.35}
  - {t: 10.0, lambda_mux: 0.55}
  - {t: 22.0, lambda_mux: 0.25}
  - {t: 34.0, lambda_mux: 0.5}
  - {t: 46.0, lambda_mux: 0.2}
  - {t: 58.0, lambda_mux: 0.4}
  - {t: 70.0, lambda_mux: 0.3}
seed: 42
