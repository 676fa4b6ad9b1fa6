name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
sweep: [0.4, high, 0.8]
