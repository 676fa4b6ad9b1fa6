# Held-out fusion scenario (benchmarks/suites/fusion_heldout.yaml, docs/fusion.md): nothing of
# it was used to set the fusion options. Touring bike, 25 m/s, 2.5x sensor noise, a_x bias
# -0.1 m/s^2, 1.5 s sawtooth segments; asphalt patches of each wet class at other water heights
# and lengths than fusion_wet_patches.yaml.
name: test_touring_asphalt
description: >-
  Touring bike, 25 m/s, noisy, a_x bias: asphalt wet 0.3 mm, damp 0.05 mm, ponding 1.5 mm
bike: ../../../data/bikes/touring.yaml
front_tyre: ../../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 25.0    # m/s
duration: 62.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.125, omega1: 0.125, omega2: 0.125}
  bias: {ax: -0.1, omega1: 0.0, omega2: 0.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 1.5
  wheelie_margin: 0.95
  drag_compensation: true
road:
  segments:
    - {t: 0.0, surface: asphalt, water_mm: 0.0}
    - {t: 8.0, surface: asphalt, water_mm: 0.3}    # wet: lambda 0.620, mu_max 0.849
    - {t: 18.0, surface: asphalt, water_mm: 0.0}
    - {t: 26.0, surface: asphalt, water_mm: 0.05}  # damp: lambda 0.843, mu_max 1.154
    - {t: 36.0, surface: asphalt, water_mm: 0.0}
    - {t: 44.0, surface: asphalt, water_mm: 1.5}   # ponding: lambda 0.600, mu_max 0.821
    - {t: 54.0, surface: asphalt, water_mm: 0.0}
seed: 3301
