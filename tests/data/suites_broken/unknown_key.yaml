name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
sweeps: [0.4, 0.8]
