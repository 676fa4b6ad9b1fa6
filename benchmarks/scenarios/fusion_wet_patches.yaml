# Wet patches the wetness sensor sees: the paper's sawtooth (drive/brake ramps of 2 s) on dry
# asphalt with a wet asphalt patch (0.5 mm of water) and a ponding concrete patch (2 mm).
# lambda_mux follows from surface and water height (road.segments, docs/plant.md).
name: fusion_wet_patches
description: >-
  Sawtooth on asphalt: dry, wet 0.5 mm, dry, concrete ponding 2 mm, dry (10 s each)
initial_speed: 20.0
duration: 50.0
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
    - {t: 10.0, surface: asphalt, water_mm: 0.5}
    - {t: 20.0, surface: asphalt, water_mm: 0.0}
    - {t: 30.0, surface: concrete, water_mm: 2.0}
    - {t: 40.0, surface: asphalt, water_mm: 0.0}
seed: 101
