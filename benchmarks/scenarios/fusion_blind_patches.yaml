# Patches the wetness sensor gets wrong: oil and sand (slippery, dry to the sensor) and a rough
# concrete patch that is wet (0.8 mm) but keeps its grip. The effect-based estimate has to win.
name: fusion_blind_patches
description: >-
  Sawtooth: dry asphalt, oil, dry, sand, dry, rough concrete wet 0.8 mm, dry (10 s each)
initial_speed: 20.0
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
    - {t: 0.0, surface: asphalt}
    - {t: 10.0, surface: oil}
    - {t: 20.0, surface: asphalt}
    - {t: 30.0, surface: sand}
    - {t: 40.0, surface: asphalt}
    - {t: 50.0, surface: rough_concrete, water_mm: 0.8}
    - {t: 60.0, surface: asphalt}
seed: 202
