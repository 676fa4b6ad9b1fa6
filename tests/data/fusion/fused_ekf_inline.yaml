# A fused joint EKF with its inner estimator inline (the built-in ekf defaults).
type: fused
name: fused-ekf
inner:
  type: ekf
  model:
    same_tyres: true
    simplified_mf: {stiffness_law: full, sign_dependent_curvature: true}
  options: {}
fusion:
  classifier: ../../../data/wetness/fender.yaml
  prior: {dry: 1.0, damp: 0.85, wet: 0.65, ponding: 0.55}
  min_confidence: 0.9
  sigma: 0.15
