# paper_sawtooth with plant tyres whose slip stiffness is LKX = 0.85 of the .tir files' (both
# tyres; pressure, temperature, wear, load move it by 10-30 %). The estimators presume the
# files' stiffness. Suite benchmarks/suites/tyre_mismatch.yaml, docs/ekf.md "Slip stiffness".
name: lkx_085
description: paper_sawtooth, plant LKX = 0.85 on both tyres
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
front_tyre_scaling: {LKX: 0.85}
rear_tyre_scaling: {LKX: 0.85}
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
