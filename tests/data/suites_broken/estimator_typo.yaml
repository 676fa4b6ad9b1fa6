name: broken
scenarios: s.yaml
estimators:
  - type: ekf
    nmae: a
