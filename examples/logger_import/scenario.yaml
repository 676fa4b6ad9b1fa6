# The ride behind ride.csv (make_ride_csv.py): 8 s of the paper's sawtooth (2 s drive ramps
# with rear torque, 2 s brake ramps with front torque, e = 0.8) at 20 m/s on the shipped sport
# tourer, the road's friction dropping from lambda_mux 1.0 to 0.6 at 4 s.
name: logger_example
description: 8 s sawtooth, e = 0.8, lambda_mux 1.0 -> 0.6 at 4 s (the logger-import example)
bike: ../../data/bikes/sport_tourer.yaml
front_tyre: ../../data/tyres/front_120_70_ZR17.tir
rear_tyre: ../../data/tyres/rear_180_55_ZR17.tir
initial_speed: 20.0    # m/s
duration: 8.0          # s
step: 0.001            # s
sensors:
  rate: 1000           # Hz
  noise: {ax: 0.05, omega1: 0.05, omega2: 0.05}
  bias: {ax: 0.0, omega1: 0.0, omega2: 0.0}
  torque_noise: {T1: 0.0, T2: 0.0}
manoeuvre:
  type: sawtooth
  excitation: 0.8
  segment: 2.0
  wheelie_margin: 0.95
  drag_compensation: true
friction:
  - {t: 0.0, lambda_mux: 1.0}
  - {t: 4.0, lambda_mux: 0.6}
seed: 3
