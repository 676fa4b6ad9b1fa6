# Damp patches (water films below 0.2 mm, the classifier's damp class), a training scenario of
# the fusion suites: the paper's sawtooth (drive/brake ramps of 2 s) at 22 m/s on dry asphalt
# with a damp asphalt patch (0.03 mm), a damp concrete patch (0.08 mm) and a damp asphalt patch
# near the wet boundary (0.15 mm). lambda_mux follows from surface and water height
# (road.segments, docs/plant.md): mu_max 1.23, 1.13 and 0.94 on the shipped tyres.
name: fusion_damp_patches
description: >-
  Sawtooth on asphalt at 22 m/s: dry, damp 0.03 mm, dry, concrete damp 0.08 mm, dry, damp
  0.15 mm, dry (10 s each)
initial_speed: 22.0
duration: 70.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.05, omega1: 0.05, omega2: 0.05}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
road:
  segments:
    - {t: 0.0, surface: asphalt, water_mm: 0.0}
    - {t: 10.0, surface: asphalt, water_mm: 0.03}
    - {t: 20.0, surface: asphalt, water_mm: 0.0}
    - {t: 30.0, surface: concrete, water_mm: 0.08}
    - {t: 40.0, surface: asphalt, water_mm: 0.0}
    - {t: 50.0, surface: asphalt, water_mm: 0.15}
    - {t: 60.0, surface: asphalt, water_mm: 0.0}
seed: 303
