name: broken
scenarios: s.yaml
sweep: [0.8]
estimators:
  - {use: /tmp/x.yaml}
