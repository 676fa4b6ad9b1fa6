format: motomu-wetness-model-1
analysis: {segment_s: 0.002, overlap: 0, window: rectangular, window_s: 0.004, hop_s: 0.002}
band_hz: [100, 400]
speed_ref_mps: 10
speed_min_mps: 0
speed_trained_mps: [1, 40]
classes:
  dry: {intercept_db: -20, slope_db: 0, sigma_db: 0.001, windows: 1}
  damp: {intercept_db: -10, slope_db: -1000, sigma_db: 100, windows: 0}
  wet: {intercept_db: 0, slope_db: 1000, sigma_db: 5, windows: 3}
  ponding: {intercept_db: 400, slope_db: 0, sigma_db: 1, windows: 0}
water_height: [0, 0.5, -1]
