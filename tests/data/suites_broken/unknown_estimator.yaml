name: broken
scenarios: s.yaml
estimators:
  - no-such-estimator
