name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
sweep: [0.4, 0.8, 0.40]
