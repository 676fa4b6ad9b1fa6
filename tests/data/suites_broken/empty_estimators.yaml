name: broken
scenarios: s.yaml
estimators: []
