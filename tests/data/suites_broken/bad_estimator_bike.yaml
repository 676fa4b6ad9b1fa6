name: broken
scenarios: s.yaml
estimators:
  - {type: ekf, name: a}
estimator_bike: plant
