# motomu wetness classifier (written by `motomu wetness train`; see docs/wetness.md).
# Band power P_db = 10 log10(band-integrated Welch power / 1 V^2) per analysis window;
# per class: P_db ~ N(intercept_db + slope_db log10(v / speed_ref_mps), sigma_db).
format: motomu-wetness-model-1
mount: fender
provenance: "suite train: 26496 windows from 24 runs (13728 transient or flagged left out), speeds 50.00000153-109.9999992 km/h, band chosen on a 500 Hz grid, separation 4.128637643"
analysis:
  segment_s: 0.01
  overlap: 0.5
  window: hann
  window_s: 0.1
  hop_s: 0.025
  constant_tolerance_v: 1e-09
  clip_fraction: 0.01
band_hz: [14500.2, 14500.5]
speed_ref_mps: 22.22
speed_min_mps: 8
speed_trained_mps: [13.88888931, 30.55555534]
classes:
  dry: {intercept_db: -68.56545373, slope_db: 7.083676003, sigma_db: 2.014806237, windows: 13728}
  damp: {intercept_db: -41.64767629, slope_db: 33.57431639, sigma_db: 3.195546702, windows: 3648}
  wet: {intercept_db: -33.71237066, slope_db: 33.55548586, sigma_db: 3.022632996, windows: 5472}
  ponding: {intercept_db: -25.88119939, slope_db: 33.01812236, sigma_db: 2.00209433, windows: 3648}
# log10(h / mm) = g0 + g1 P_db + g2 log10(v / speed_ref_mps)
water_height: [2.451768653, 0.08493838456, -2.837564947]
