# Production-bike training scenario (benchmarks/suites/production_tuning.yaml, docs/sensors.md):
# the touring bike with every production error of docs/sensors.md, at other magnitudes and
# signs than production_sawtooth.yaml (which stays held out), and another friction schedule.
name: prod_train_touring
description: touring bike, tone rings 42/54 teeth on CAN, accelerometer, torque, radius and grade errors, steps to 0.5 and 0.3
bike: ../../../data/bikes/touring.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0
duration: 60.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.05, omega1: 0.0, omega2: 0.0}
  bias: {ax: -0.10, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
  wheel_speed:
    rate: 100
    latency: 0.010
    min_speed: 2.5
    pitch_error: 0.004
    jitter: 2.0e-6
    timer_resolution: 1.0e-6
    signal_resolution: 0.0145
    front: {teeth: 42}
    rear: {teeth: 54}
  accelerometer:
    scale_error: -0.015
    mounting_pitch_deg: -0.7
    engine_ratio: 4.6
    orders:
      - {order: 1, amplitude: 0.15}
      - {order: 2, amplitude: 0.25}
  torque_error: {T2_gain: 1.05, T2_lag: 0.02, T1_gain: 0.90, T1_lag: 0.0}
radius_error: {front: -0.004, rear: 0.008}
road:
  grade:
    - {t: 0.0, percent: 0.0}
    - {t: 10.0, percent: -3.0}
    - {t: 25.0, percent: 3.0}
    - {t: 40.0, percent: -3.0}
    - {t: 55.0, percent: 3.0}
    - {t: 60.0, percent: 1.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
friction:
  - {t: 0.0, lambda_mux: 1.0}
  - {t: 12.0, lambda_mux: 0.5}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.3}
  - {t: 48.0, lambda_mux: 0.8}
seed: 31
