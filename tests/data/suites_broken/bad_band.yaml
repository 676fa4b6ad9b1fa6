name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
band: 1.5
