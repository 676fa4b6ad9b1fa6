name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: same}
  - type: ekf-paper
    name: same
