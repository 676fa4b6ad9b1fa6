# Held-out fusion scenario (benchmarks/suites/fusion_heldout.yaml, docs/fusion.md): nothing of
# it was used to set the fusion options. Sport tourer, 17 m/s, 2x sensor noise, torque noise
# 10 N m, 2.5 s sawtooth segments; a dry concrete road with a wet concrete patch, an oil patch the
# sensor cannot see, and a damp asphalt patch.
name: test_concrete_mixed
description: >-
  Sport tourer, 17 m/s, noisy torques: concrete wet 0.6 mm, oil, asphalt damp 0.1 mm
bike: ../../../data/bikes/sport_tourer.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 17.0    # m/s
duration: 60.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.1, omega1: 0.1, omega2: 0.1}
  torque_noise: {T1: 10.0, T2: 10.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.5
  wheelie_margin: 0.95
  drag_compensation: true
road:
  segments:
    - {t: 0.0, surface: concrete, water_mm: 0.0}   # lambda 0.950, mu_max 1.300
    - {t: 10.0, surface: concrete, water_mm: 0.6}  # wet: lambda 0.655, mu_max 0.897
    - {t: 20.0, surface: asphalt, water_mm: 0.0}
    - {t: 30.0, surface: oil}                      # dry to the sensor: lambda 0.35, mu_max 0.479
    - {t: 38.0, surface: asphalt, water_mm: 0.0}
    - {t: 46.0, surface: asphalt, water_mm: 0.1}   # damp: lambda 0.747, mu_max 1.022
    - {t: 54.0, surface: asphalt, water_mm: 0.0}
seed: 3302
