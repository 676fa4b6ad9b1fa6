# Production-bike errors, one at a time and all together (docs/sensors.md): each error of
# production_sawtooth.yaml on its own on the paper sawtooth at three magnitudes (small,
# typical = the value in production_sawtooth.yaml, large), then all of them together, next to
# the error-free paper_sawtooth. Which error breaks which estimator and by how much: the
# per-scenario table of scripts/production_table.py (docs/sensors.md, "Measured effect").
# Scenario variants: {file, name, set: {scenario keys merged into the file}} (docs/harness.md).
name: production
description: >-
  paper_sawtooth with each production error alone (tone-ring wheel speeds, accelerometer,
  drive torque, brake torque, rolling radii, road grade; three magnitudes) and all together
  (production_sawtooth), for ekf-paper, ekf and mhe, and the estimators that model the errors
  (mhe-errors, ekf-production, mhe-production).
scenarios:
  - ../scenarios/paper_sawtooth.yaml
  # ABS tone rings on CAN (noise/bias of the wheel speeds off: the ring's errors replace them).
  - file: ../scenarios/paper_sawtooth.yaml
    name: wheel_speed_small
    set:
      sensors:
        noise: {omega1: 0.0, omega2: 0.0}
        wheel_speed: {teeth: 96, rate: 200, latency: 0.005, min_speed: 2.5, pitch_error: 0.001,
                      jitter: 1.0e-6, timer_resolution: 1.0e-6, signal_resolution: 0.0145}
  - file: ../scenarios/paper_sawtooth.yaml
    name: wheel_speed_typical
    set:
      sensors:
        noise: {omega1: 0.0, omega2: 0.0}
        wheel_speed: {teeth: 48, rate: 100, latency: 0.010, min_speed: 2.5, pitch_error: 0.003,
                      jitter: 2.0e-6, timer_resolution: 1.0e-6, signal_resolution: 0.0145}
  - file: ../scenarios/paper_sawtooth.yaml
    name: wheel_speed_large
    set:
      sensors:
        noise: {omega1: 0.0, omega2: 0.0}
        wheel_speed: {teeth: 32, rate: 50, latency: 0.030, min_speed: 2.5, pitch_error: 0.01,
                      jitter: 5.0e-6, timer_resolution: 4.0e-6, signal_resolution: 0.0578}
  # Accelerometer: zero-g offset, sensitivity, mounting pitch, engine-order vibration.
  - file: ../scenarios/paper_sawtooth.yaml
    name: accelerometer_small
    set:
      sensors:
        bias: {ax: 0.05}
        accelerometer: {scale_error: 0.01, mounting_pitch_deg: 0.3, engine_ratio: 5.4,
                        orders: [{order: 1, amplitude: 0.03}, {order: 2, amplitude: 0.1}]}
  - file: ../scenarios/paper_sawtooth.yaml
    name: accelerometer_typical
    set:
      sensors:
        bias: {ax: 0.15}
        accelerometer: {scale_error: 0.02, mounting_pitch_deg: 1.0, engine_ratio: 5.4,
                        orders: [{order: 1, amplitude: 0.1}, {order: 2, amplitude: 0.3}]}
  - file: ../scenarios/paper_sawtooth.yaml
    name: accelerometer_large
    set:
      sensors:
        bias: {ax: 0.4}
        accelerometer: {scale_error: 0.05, mounting_pitch_deg: 3.0, engine_ratio: 5.4,
                        orders: [{order: 1, amplitude: 0.3}, {order: 2, amplitude: 1.0}]}
  # Drive torque from the engine map: gain error and lag.
  - file: ../scenarios/paper_sawtooth.yaml
    name: drive_torque_small
    set: {sensors: {torque_error: {T2_gain: 0.98, T2_lag: 0.01}}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: drive_torque_typical
    set: {sensors: {torque_error: {T2_gain: 0.95, T2_lag: 0.03}}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: drive_torque_large
    set: {sensors: {torque_error: {T2_gain: 0.85, T2_lag: 0.08}}}
  # Brake torque from caliper pressure: pad-friction gain.
  - file: ../scenarios/paper_sawtooth.yaml
    name: brake_torque_small
    set: {sensors: {torque_error: {T1_gain: 1.05}}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: brake_torque_typical
    set: {sensors: {torque_error: {T1_gain: 1.15}}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: brake_torque_large
    set: {sensors: {torque_error: {T1_gain: 1.30}}}
  # Rolling radii of the plant vs the bike file's (front/rear relative).
  - file: ../scenarios/paper_sawtooth.yaml
    name: radius_small
    set: {radius_error: {front: 0.002, rear: -0.004}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: radius_typical
    set: {radius_error: {front: 0.005, rear: -0.010}}
  - file: ../scenarios/paper_sawtooth.yaml
    name: radius_large
    set: {radius_error: {front: 0.010, rear: -0.025}}
  # Road grade: rolling waves with zero net climb, peak +-2 / 4 / 8 %.
  - file: ../scenarios/paper_sawtooth.yaml
    name: grade_small
    set:
      road: {grade: [{t: 0, percent: 0}, {t: 6, percent: 2}, {t: 18, percent: -2},
                     {t: 30, percent: 2}, {t: 42, percent: -2}, {t: 54, percent: 2},
                     {t: 66, percent: -2}, {t: 78, percent: 2}, {t: 90, percent: -2},
                     {t: 96, percent: 0}]}
  - file: ../scenarios/paper_sawtooth.yaml
    name: grade_typical
    set:
      road: {grade: [{t: 0, percent: 0}, {t: 6, percent: 4}, {t: 18, percent: -4},
                     {t: 30, percent: 4}, {t: 42, percent: -4}, {t: 54, percent: 4},
                     {t: 66, percent: -4}, {t: 78, percent: 4}, {t: 90, percent: -4},
                     {t: 96, percent: 0}]}
  - file: ../scenarios/paper_sawtooth.yaml
    name: grade_large
    set:
      road: {grade: [{t: 0, percent: 0}, {t: 6, percent: 8}, {t: 18, percent: -8},
                     {t: 30, percent: 8}, {t: 42, percent: -8}, {t: 54, percent: 8},
                     {t: 66, percent: -8}, {t: 78, percent: 8}, {t: 90, percent: -8},
                     {t: 96, percent: 0}]}
  # Everything at its typical value.
  - ../scenarios/production_sawtooth.yaml
estimators:
  - ekf-paper
  - ekf
  - {use: mhe, name: mhe, options: {budget_ms: 0}}   # as in paper.yaml: no wall-clock budget
  # Estimators that model the errors (docs/sensors.md, "Estimators that cope"): the fitted MHE
  # with every sensor and road error as a window parameter (no alignment: right for the 1 kHz
  # wheel speeds of the single-error rows), and the production configs, whose alignment (CAN
  # wheel-speed age 16 ms, drive-torque lag 30 ms) is the one of production_sawtooth.
  - {use: mhe-fitted, name: mhe-errors, options: {budget_ms: 0, ax_offset: {mode: estimate},
     grade: {mode: estimate}, radius_scale: {mode: estimate}, torque_scale: {mode: estimate}}}
  - ekf-production
  - {use: mhe-production, options: {budget_ms: 0}}
reference_excitation: 0.8
# Two grid points and two seeds keep the 20 scenarios within ~15 min on 2 cores; the threshold
# is then 0.6, 0.8 or none (run with --seeds N for more).
sweep: [0.6, 0.8]
seeds: 2
band: 0.10
required_fraction: 0.95
rmse_skip_s: 1.0
trace_rate_hz: 100
