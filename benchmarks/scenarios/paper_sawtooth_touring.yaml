# The paper_sawtooth.yaml manoeuvre on the second bike (data/bikes/touring.yaml: 336 kg,
# 1.54 m wheelbase, lower c.g. ratio): its wheelie/stoppie limits (b/h = 1.27, a/h = 1.35) lie
# above 0.95 x e x mu_peak at e = 0.8, so no ramp is capped, unlike the sport-tourer's drive
# ramps on dry road. Same tyres, sensors, friction schedule and seed.
name: paper_sawtooth_touring
description: Paper Fig. 2 sawtooth on the touring bike, e = 0.8
bike: ../../data/bikes/touring.yaml
front_tyre: ../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0
duration: 96.0
step: 0.001
sensors:
  rate: 1000
  noise: {ax: 0.05, omega1: 0.05, omega2: 0.05}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
friction:
  - {t: 0.0, lambda_mux: 1.0}
  - {t: 12.0, lambda_mux: 0.6}
  - {t: 24.0, lambda_mux: 1.0}
  - {t: 36.0, lambda_mux: 0.4}
  - {t: 48.0, lambda_mux: 1.0}
  - {t: 60.0, lambda_mux: 0.7}
  - {t: 72.0, lambda_mux: 1.0}
seed: 1
