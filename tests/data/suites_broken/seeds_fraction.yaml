name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
seeds: 2.5
