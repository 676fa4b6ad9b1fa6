# The manoeuvre of Klinger et al., Fig. 2: alternating 2 s ramps of rear drive torque (T2 > 0)
# and front brake torque (T1 < 0), peaks chosen so that the traction coefficient of the
# excited tyre reaches e = 0.8 of its true friction potential at the end of each ramp, with
# instantaneous steps of the road scaling factor lambda_mux. Every friction level lasts 12 s
# = three drive/brake pairs; the first step comes after 12 s.
name: paper_sawtooth
description: >-
  Paper Fig. 2 sawtooth, e = 0.8, lambda_mux 1.0 -> 0.6 -> 1.0 -> 0.4 -> 1.0 -> 0.7 -> 1.0
bike: ../../data/bikes/sport_tourer.yaml
front_tyre: ../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0    # m/s
duration: 96.0         # s: 7 friction levels of 12 s, the last one 24 s
step: 0.001            # s, RK4 step (1 kHz)
sensors:
  rate: 1000           # Hz
  noise: {ax: 0.05, omega1: 0.05, omega2: 0.05}
  bias: {ax: 0.0, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0         # s per ramp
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
