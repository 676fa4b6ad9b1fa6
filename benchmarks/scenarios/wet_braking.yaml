# Straight-line front braking from 25 m/s on a wet road (lambda_mux = 0.6): after 1 s of free
# rolling the front brake torque ramps over 1.5 s to the torque at which the front tyre reaches
# e = 0.7 of its friction potential, then holds it until the bike has slowed down.
name: wet_braking
description: Front-brake ramp to e = 0.7 at lambda_mux 0.6, then held
initial_speed: 25.0
duration: 6.0
step: 0.001
sensors:
  rate: 1000
manoeuvre:
  type: braking
  start: 1.0
  ramp: 1.5
  excitation: 0.7
friction:
  - {t: 0.0, lambda_mux: 0.6}
seed: 1
