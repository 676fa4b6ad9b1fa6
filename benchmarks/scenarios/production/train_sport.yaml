# Production-bike training scenario (benchmarks/suites/production_tuning.yaml, docs/sensors.md):
# the sport tourer with larger production errors than production_sawtooth.yaml (held out), a
# net climb and another friction schedule.
name: prod_train_sport
description: sport tourer, 48-tooth rings on CAN, larger accelerometer, torque and radius errors, a climb, steps to 0.7 and 0.45
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 22.0
duration: 60.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.08, omega1: 0.0, omega2: 0.0}
  bias: {ax: 0.25, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
  wheel_speed: {teeth: 48, rate: 100, latency: 0.010, min_speed: 2.5, pitch_error: 0.003,
                jitter: 2.0e-6, timer_resolution: 1.0e-6, signal_resolution: 0.0145}
  accelerometer:
    scale_error: 0.03
    mounting_pitch_deg: 1.5
    engine_ratio: 5.4
    orders:
      - {order: 1, amplitude: 0.1}
      - {order: 2, amplitude: 0.4}
  torque_error: {T2_gain: 0.90, T2_lag: 0.05, T1_gain: 1.22, T1_lag: 0.0}
radius_error: {front: 0.008, rear: -0.015}
road:
  grade:
    - {t: 0.0, percent: 0.0}
    - {t: 15.0, percent: 5.0}
    - {t: 35.0, percent: 5.0}
    - {t: 45.0, percent: -2.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
friction:
  - {t: 0.0, lambda_mux: 1.0}
  - {t: 12.0, lambda_mux: 0.7}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.45}
  - {t: 48.0, lambda_mux: 0.9}
seed: 37
