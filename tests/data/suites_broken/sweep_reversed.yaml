name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
sweep:
  from: 0.9
  to: 0.3
  step: 0.05
