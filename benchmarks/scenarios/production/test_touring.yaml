# Production-bike held-out scenario (benchmarks/suites/production_tuning.yaml): the paper
# sawtooth and schedule on the touring bike with the typical errors of production_sawtooth.yaml
# (42-tooth rings, the other signs of the radius errors).
name: prod_test_touring
description: touring bike, paper schedule, typical production errors, 42-tooth rings
bike: ../../../data/bikes/touring.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0
duration: 96.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.05, omega1: 0.0, omega2: 0.0}
  bias: {ax: 0.15, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
  wheel_speed: {teeth: 42, rate: 100, latency: 0.010, min_speed: 2.5, pitch_error: 0.003,
                jitter: 2.0e-6, timer_resolution: 1.0e-6, signal_resolution: 0.0145}
  accelerometer:
    scale_error: 0.02
    mounting_pitch_deg: 1.0
    engine_ratio: 5.0
    orders:
      - {order: 1, amplitude: 0.1}
      - {order: 2, amplitude: 0.3}
  torque_error: {T2_gain: 0.95, T2_lag: 0.03, T1_gain: 1.15, T1_lag: 0.0}
radius_error: {front: -0.005, rear: 0.010}
road:
  grade:
    - {t: 0.0, percent: 0.0}
    - {t: 6.0, percent: 4.0}
    - {t: 18.0, percent: -4.0}
    - {t: 30.0, percent: 4.0}
    - {t: 42.0, percent: -4.0}
    - {t: 54.0, percent: 4.0}
    - {t: 66.0, percent: -4.0}
    - {t: 78.0, percent: 4.0}
    - {t: 90.0, percent: -4.0}
    - {t: 96.0, percent: 0.0}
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
seed: 41
