name: broken
estimators:
  - {type: ekf, name: a}
