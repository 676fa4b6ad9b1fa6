name: broken
scenarios: s.yaml
estimators:
  - {name: a, options: {}}
